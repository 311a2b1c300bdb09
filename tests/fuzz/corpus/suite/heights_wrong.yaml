case: c1.yaml
records: [{synthetic: {seed: 1}}]
criteria:
  gravity: 981
  storey_heights: [400, 400]
