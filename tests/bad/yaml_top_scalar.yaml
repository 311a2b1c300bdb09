# expect: 2:1: the case file must be a mapping of keys, not a value
just some words
