# g4motion::app — the application services the command line and the Python module share, above io:
# solve(spec) (the motion kinds of a spec dispatched to the fitting layer, the result checked) and
# the one translation of the fitting layer's errors into io's located errors (spec_errors.hpp).
# fmt is used only in src/ (private).
g4motion_layer(app g4motion::io g4motion::fitting)
target_link_libraries(g4motion_app PRIVATE fmt::fmt)
