// placeholder: area flighttest
