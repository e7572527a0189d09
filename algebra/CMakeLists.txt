# g4motion::algebra — the paper's Section 2 (static: version.cpp; the rest is in the headers).
# Public headers include Eigen (Eigen/Core, Eigen/Geometry) and Boost (laurent.hpp:
# boost/container/small_vector.hpp, boost/multiprecision/number.hpp); nothing else.
g4motion_layer(algebra Eigen3::Eigen Boost::headers)
