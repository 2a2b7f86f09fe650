// placeholder: area report
