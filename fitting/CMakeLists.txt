g4motion_layer(fitting g4motion::motion Ceres::ceres)
