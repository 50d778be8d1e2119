// The lattices of exercises 3, 4 and bonus 1: particle and spring counts against the closed form,
// in 2D and 3D.
#include <springs/scenes/lattice.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace springs;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("The 4 x 8 lattice has 32 particles and 94 springs, all at rest length", "[lattice]") {
  scenes::LatticeDefinition<2> d;
  d.counts = {8, 4};
  const auto lat = scenes::make_lattice(d);
  REQUIRE(lat.positions.rows() == 32);
  REQUIRE(lat.springs.size() == 94);
  long diagonals = 0;
  for (const auto& s : lat.springs) {
    const double length = (lat.positions.row(s.from) - lat.positions.row(s.to)).norm();
    // Positions are small integers times L and rest lengths L or sqrt(2) L: equal to rounding.
    CHECK_THAT(length, WithinRel(s.rest_length, 1e-15));
    diagonals += s.rest_length > 1.0 ? 1 : 0;
  }
  CHECK(diagonals == 2 * 3 * 7);
  CHECK_NOTHROW(SpringList::build(32, lat.springs));  // no duplicates, no self-springs
  // The bottom row is particles 0..7, left to right.
  CHECK(lat.positions(7, 0) == 7.0);
  CHECK(lat.positions(7, 1) == 0.0);
  CHECK(lat.positions(8, 1) == 1.0);
}

TEST_CASE("Lattice spring counts follow the closed form in 2D and 3D", "[lattice]") {
  for (long r = 1; r <= 5; ++r) {
    for (long c = 1; c <= 5; ++c) {
      scenes::LatticeDefinition<2> d;
      d.counts = {c, r};
      const auto lat = scenes::make_lattice(d);
      CHECK(static_cast<long>(lat.springs.size()) == r * (c - 1) + (r - 1) * c + 2 * (r - 1) * (c - 1));
    }
  }
  // A 2 x 2 x 2 cube joins every pair of its 8 corners: 12 edges, 12 face and 4 body diagonals.
  scenes::LatticeDefinition<3> d3;
  d3.counts = {2, 2, 2};
  const auto cube = scenes::make_lattice(d3);
  CHECK(cube.springs.size() == 28);
  CHECK(scenes::lattice_neighbour_offsets<3>().size() == 13);
  CHECK_THROWS_AS(scenes::make_lattice(scenes::LatticeDefinition<2>{}), std::invalid_argument);  // counts 0
}

TEST_CASE("3D lattice spring counts follow the closed form", "[lattice][3d]") {
  for (long a = 1; a <= 4; ++a) {
    for (long b = 1; b <= 4; ++b) {
      for (long c = 1; c <= 3; ++c) {
        scenes::LatticeDefinition<3> d;
        d.counts = {a, b, c};
        const auto lat = scenes::make_lattice(d);
        // Axis springs, two face diagonals per face orientation, four body diagonals per cell.
        const long axis = (a - 1) * b * c + a * (b - 1) * c + a * b * (c - 1);
        const long face = 2 * ((a - 1) * (b - 1) * c + (a - 1) * b * (c - 1) + a * (b - 1) * (c - 1));
        const long body = 4 * (a - 1) * (b - 1) * (c - 1);
        CHECK(static_cast<long>(lat.springs.size()) == axis + face + body);
      }
    }
  }
}
