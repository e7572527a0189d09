# g4motion::io — reading and writing what users write by hand or by script: solve specs, motion
# files; strict JSON with pointer-located errors; one atomic file writer. The error hierarchy
# (errors.hpp, with its one map to exit statuses) and the calc language come from g4motion::calc,
# below io on the algebra alone. Nothing here prints.
# nlohmann_json is public (json.hpp includes it); fmt is used only in src/ (private).
g4motion_layer(io g4motion::calc g4motion::fitting nlohmann_json::nlohmann_json)
target_link_libraries(g4motion_io PRIVATE fmt::fmt)
