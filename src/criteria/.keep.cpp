// placeholder: area criteria
