case: nowhere.yaml
records: [{synthetic: {seed: 1}}]
