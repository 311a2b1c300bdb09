# expect: complex mapping keys
? n:	?
