# tabular
