#include <catch2/catch.hpp>

#include "core/input_error.h"

TEST_CASE("InputError names file, key and reason on one line") {
  esv::InputError e("c.toml", "plant.kappa", "must be >= 0, got -1");
  CHECK(std::string(e.what()) == "c.toml: plant.kappa: must be >= 0, got -1");
  CHECK(std::string(e.what()).find('\n') == std::string::npos);
}
