// placeholder: area control
