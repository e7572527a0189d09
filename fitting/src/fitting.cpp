// fitting layer library unit.
namespace g4motion::fitting_detail {}
