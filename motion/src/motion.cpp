// motion layer library unit.
namespace g4motion::motion_detail {}
