// The factory of the serial reference backend (its passes are in host/reference/*_reference.cpp).
#include "reference/reference_backend.hpp"

#include <memory>

namespace lidar_refine {

std::unique_ptr<Backend> make_reference_backend() {
    return std::make_unique<reference::ReferenceBackend>();
}

}  // namespace lidar_refine
