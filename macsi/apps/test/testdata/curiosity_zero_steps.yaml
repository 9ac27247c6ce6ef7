# a curiosity-experiment config with no decision steps
steps: 0
