// Fixture of the layering self-test: a service must not include another service.
#include "services/beta/beta.hpp"
