// placeholder: area io
