# expect: 2:3: the case file must be a mapping of keys, not a list
- structure
- dampers
