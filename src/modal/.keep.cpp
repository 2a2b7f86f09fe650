// placeholder: area modal
