// Fixture of tests/layers: a flow header (may include core).
#include "kintraj/core/shared.hpp"
