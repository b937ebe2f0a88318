#include "support/default_rig.h"

#include "facies/model/ict_head.h"

namespace facies::test {

const Mesh& BuiltinHead() {
  static const Mesh head = LoadBuiltinHead(FACIES_TEST_DATA_DIR);
  return head;
}

const Rig& DefaultRig() {
  static const Rig rig = Rig::Build(
      ReadRigSpec(std::filesystem::path(FACIES_TEST_DATA_DIR) / "rigs" / "ict_default.json"),
      BuiltinHead());
  return rig;
}

}  // namespace facies::test
