// The IP types the block-design builder knows (registered in ip_catalog.cpp).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "platform/design/ip_block.h"

namespace zvp {
namespace bd {

std::vector<std::string> ip_types();
// A new, unconfigured block of `type` (one of ip_types()).
std::unique_ptr<IpBlock> make_ip(const std::string& type);

}  // namespace bd
}  // namespace zvp
