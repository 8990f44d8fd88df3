// Fixture of the layering self-test: common/ must not include a service.
#include "services/alpha/alpha.hpp"
