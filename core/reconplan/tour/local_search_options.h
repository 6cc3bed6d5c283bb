#pragma once
// The local-search keys every tour plugin built on two_opt.h shares (restarts, seed, neighbours,
// or_opt, max_segment_length), declared once. A plugin's options derive from TourSearchOptions;
// their defaults are the plugin's (its constructor may change search.restarts).
#include <cstdint>
#include <string>

#include "reconplan/config/option_schema.h"
#include "reconplan/tour/two_opt.h"

namespace reconplan {

struct TourSearchOptions {
  tsp::LocalSearchOptions search;
  std::uint64_t seed = 0;  ///< 0: the problem's seed
};

template <class Options>
void add_local_search_fields(OptionSchema<Options>& s, const std::string& seed_doc) {
  static_assert(std::is_base_of_v<TourSearchOptions, Options>, "the options must derive from TourSearchOptions");
  s.field("restarts", [](Options& o) -> int& { return o.search.restarts; })
      .range(1, 100000)
      .describe("independent starts of the local search (best kept)");
  s.field("seed", [](Options& o) -> std::uint64_t& { return o.seed; }).describe(seed_doc);
  s.field("neighbours", [](Options& o) -> int& { return o.search.neighbours; })
      .range(1, 1000)
      .describe("neighbour list size (k nearest views)");
  s.field("or_opt", [](Options& o) -> bool& { return o.search.or_opt; }).describe("Or-opt moves after 2-opt");
  s.field("max_segment_length", [](Options& o) -> int& { return o.search.max_segment_length; })
      .range(1, 10)
      .describe("longest segment moved by Or-opt");
}

}  // namespace reconplan
