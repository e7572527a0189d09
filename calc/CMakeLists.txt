# g4motion::calc — the calc language (`g4motion calc`): an interpreter of the algebra, on
# g4motion::algebra alone (no fitting, no Ceres), and the error hierarchy of every reader
# (errors.hpp: io and the commands build on it). Its headers keep their names g4motion/io/... and
# the namespace g4motion::io, so that code including them is unchanged; io links this target.
# nlohmann_json is public (calc.hpp's to_json).
g4motion_layer(calc g4motion::algebra nlohmann_json::nlohmann_json)
