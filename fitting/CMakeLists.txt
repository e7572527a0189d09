# g4motion::fitting — Sections 5 and 6. Ceres is public: ceres_fit.hpp includes ceres/manifold.h.
g4motion_layer(fitting g4motion::motion Ceres::ceres)
