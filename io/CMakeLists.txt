# g4motion::io — reading and writing what users write by hand or by script: solve specs, motion
# files, calc expressions; strict JSON with pointer-located errors; one atomic file writer; one
# error hierarchy (errors.hpp) with one map to exit statuses. Nothing here prints.
# nlohmann_json is public (json.hpp, calc.hpp include it); fmt is used only in src/ (private).
g4motion_layer(io g4motion::fitting nlohmann_json::nlohmann_json)
target_link_libraries(g4motion_io PRIVATE fmt::fmt)
