g4motion_layer(algebra Eigen3::Eigen Boost::headers fmt::fmt)
