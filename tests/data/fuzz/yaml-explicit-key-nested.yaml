format: flexmb-model
version: 1
bodies:
  - ? t:	?
