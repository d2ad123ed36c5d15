// Fixture of tests/layers: a core header that includes a module above it.
#include "kintraj/flow/field.hpp"
