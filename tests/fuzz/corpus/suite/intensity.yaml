case: c.yaml
records: [{synthetic: {seed: 1}}]
intensities: [1, -2]
