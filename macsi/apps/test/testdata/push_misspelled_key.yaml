# a push-study config with a misspelled section name
trials: 3
appearence:
  crop:
    size_px: 96
