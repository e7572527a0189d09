g4motion_layer(motion g4motion::algebra)
