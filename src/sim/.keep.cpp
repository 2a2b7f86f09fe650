// placeholder: area sim
