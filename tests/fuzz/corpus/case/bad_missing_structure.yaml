# expect: 1:1: the case file: missing required key 'structure'
name: x
