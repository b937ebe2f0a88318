// libFuzzer entry point for the Live Link Face packet decoder (DecodeLiveLinkPacket, what
// `facies live --from-livelink` reads off the network): any datagram must either decode or throw
// facies::Error, under AddressSanitizer and UndefinedBehaviorSanitizer; a decoded one encodes
// back to the same bytes.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "facies/core/error.h"
#include "facies/live/livelink_packet.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const facies::LiveLinkFrame frame = facies::DecodeLiveLinkPacket({data, size});
    const std::vector<uint8_t> again = facies::EncodeLiveLinkPacket(frame);
    if (again.size() != size || !std::equal(again.begin(), again.end(), data)) std::abort();
  } catch (const facies::Error&) {
  }
  return 0;
}
