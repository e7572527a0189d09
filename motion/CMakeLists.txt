# g4motion::motion — Sections 3 and 4; header-only (INTERFACE): a consumer needs only what algebra
# needs (Eigen, Boost headers).
g4motion_layer(motion g4motion::algebra)
