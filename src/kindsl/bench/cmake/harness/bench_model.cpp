// Loading the serialised model lives in its own translation unit: Boost
// serialisation is slow to compile, and this way it builds beside the main one.
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

#include <string>

void kb_load_model(pinocchio::Model& model, const std::string& path) { model.loadFromBinary(path); }
