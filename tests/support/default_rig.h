// The built-in head and its default rig, built once per test program.
#pragma once

#include "facies/rig/rig.h"

namespace facies::test {

const Mesh& BuiltinHead();
const Rig& DefaultRig();

}  // namespace facies::test
