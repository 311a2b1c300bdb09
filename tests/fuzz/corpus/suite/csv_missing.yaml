case: c.yaml
records: missing.csv
