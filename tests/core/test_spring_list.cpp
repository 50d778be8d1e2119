// SpringList: CSR layout and validation of every field.
#include <springs/spring_list.hpp>

#include <catch2/catch.hpp>

using springs::Spring;
using springs::SpringList;

TEST_CASE("SpringList groups springs by their smaller particle in CSR form", "[spring_list]") {
  // Given out of order and with from > to: the list normalises to from < to and sorts.
  const auto list = SpringList::build(4, {{3, 2, 1.0, 10, 0}, {0, 1, 2.0, 20, 0.5}, {2, 0, 3.0, 30, 0}});
  REQUIRE(list.size() == 3);
  REQUIRE(list.offsets == std::vector<springs::Index>{0, 2, 2, 3, 3});
  CHECK(list.other == std::vector<springs::Index>{1, 2, 3});
  CHECK(list.rest_length == std::vector<double>{2.0, 3.0, 1.0});
  CHECK(list.ks == std::vector<double>{20, 30, 10});
  CHECK(list.kd == std::vector<double>{0.5, 0, 0});
  CHECK(list.from(0) == 0);
  CHECK(list.from(1) == 0);
  CHECK(list.from(2) == 2);
  const auto back = list.to_springs();
  REQUIRE(back.size() == 3);
  CHECK(back[2].from == 2);
  CHECK(back[2].to == 3);
}

TEST_CASE("SpringList rejects invalid springs with a message naming the spring", "[spring_list][validation]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(SpringList::build(2, {{0, 1, 1, 1, 0}, {0, 2, 1, 1, 0}}),
                    Contains("spring 1 (0 -> 2)") && Contains("out of range [0, 1]"));
  CHECK_THROWS_WITH(SpringList::build(2, {{-1, 1, 1, 1, 0}}), Contains("spring 0") && Contains("out of range"));
  CHECK_THROWS_WITH(SpringList::build(2, {{1, 1, 1, 1, 0}}), Contains("spring 0 (1 -> 1)") && Contains("itself"));
  CHECK_THROWS_WITH(SpringList::build(3, {{0, 1, 1, 1, 0}, {1, 2, 1, 1, 0}, {1, 0, 1, 1, 0}}),
                    Contains("spring 2") && Contains("duplicates spring 0"));
  CHECK_THROWS_WITH(SpringList::build(2, {{0, 1, 0.0, 1, 0}}), Contains("rest length must be > 0"));
  CHECK_THROWS_WITH(SpringList::build(2, {{0, 1, -1.0, 1, 0}}), Contains("rest length must be > 0"));
  CHECK_THROWS_WITH(SpringList::build(2, {{0, 1, 1.0, -1, 0}}), Contains("ks must be >= 0"));
  CHECK_THROWS_WITH(SpringList::build(2, {{0, 1, 1.0, 1, -0.1}}), Contains("kd must be >= 0"));
  CHECK_NOTHROW(SpringList::build(2, {{0, 1, 1.0, 0, 0}}));  // ks = 0 and kd = 0 are allowed
}
