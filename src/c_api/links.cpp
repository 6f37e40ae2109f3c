// The per-kind options links (STYLE.md, "Kinds as plug-ins"): every link's defaults and exported
// sized init, the table of link types, and the one reader of both chains (tm_describe_options.next
// and tm_distance_options.next).
#include "c_api/api.h"

#include "kinds/describe.h"

using namespace topomatch::capi;

namespace {

tm_geodesic_method to_method(tp::GeodesicSolver solver) {
  return solver == tp::GeodesicSolver::kDijkstra     ? TM_GEODESIC_DIJKSTRA
         : solver == tp::GeodesicSolver::kHeatMethod ? TM_GEODESIC_HEAT
                                                     : TM_GEODESIC_FAST_MARCHING;
}

template <class T>
T link_head(uint32_t type) {
  T o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.type = type;
  o.next = nullptr;
  return o;
}

}  // namespace

namespace topomatch::capi {

tm_heat_describe_options heat_describe_defaults() {
  tm_heat_describe_options o;
  std::memset(&o, 0, sizeof o);
  const tp::HeatKernelOptions d;
  o.struct_size = sizeof o;
  o.type = TM_OPTIONS_HEAT_DESCRIBE;
  o.next = nullptr;
  o.eigenpairs = d.eigenpairs;
  o.times = d.times;
  o.min_time = d.min_time;
  o.max_time = d.max_time;
  o.quantiles = d.quantiles;
  o.spectrum = d.spectrum;
  return o;
}

tm_bdla_describe_options bdla_describe_defaults() {
  auto o = link_head<tm_bdla_describe_options>(TM_OPTIONS_BDLA_DESCRIBE);
  const tp::DescribeOptions d;
  o.seed_count = d.topology.seed_count;
  o.distances = to_method(d.features.distances);
  o.normal_angle_threshold_deg = d.topology.normal_angle_threshold_deg;
  o.min_final_fraction = d.topology.min_final_fraction;
  return o;
}

tm_d2_describe_options d2_describe_defaults() {
  auto o = link_head<tm_d2_describe_options>(TM_OPTIONS_D2_DESCRIBE);
  const tp::D2Options d;
  o.sample_pairs = d.sample_pairs;
  o.bins = d.bins;
  o.seed = d.seed;
  return o;
}

tm_mlsd_describe_options mlsd_describe_defaults() {
  auto o = link_head<tm_mlsd_describe_options>(TM_OPTIONS_MLSD_DESCRIBE);
  const tp::MlsdFeatureOptions d;
  o.min_branch_fraction = d.min_branch_fraction;
  o.centre_samples = d.centre_samples;
  o.noise_filter = d.lsd.noise_filter ? 1 : 0;
  return o;
}

tm_strings_describe_options strings_describe_defaults() {
  auto o = link_head<tm_strings_describe_options>(TM_OPTIONS_STRINGS_DESCRIBE);
  const tp::TopologicalStringOptions d;
  o.sdf_rays = d.sdf.rays;
  o.exact_integral = d.exact_integral_geodesic ? 1 : 0;
  o.cone_angle_deg = d.sdf.cone_angle_deg;
  o.base_vertices = d.base_vertices;
  o.tip_radius_factor = d.tip_radius_factor;
  o.node_spacing_factor = d.node_spacing_factor;
  return o;
}

tm_mrg_describe_options mrg_describe_defaults() {
  auto o = link_head<tm_mrg_describe_options>(TM_OPTIONS_MRG_DESCRIBE);
  const tp::MrgFeatureOptions d;
  o.resolution = d.graph.resolution;
  o.base_vertices = d.integral.base_vertices;
  return o;
}

tm_heat_distance_options heat_distance_defaults() {
  auto o = link_head<tm_heat_distance_options>(TM_OPTIONS_HEAT_DISTANCE);
  o.spectrum_weight = tp::HeatDistanceOptions{}.spectrum_weight;
  return o;
}

tm_fused_distance_options fused_distance_defaults() {
  auto o = link_head<tm_fused_distance_options>(TM_OPTIONS_FUSED_DISTANCE);
  o.strings_weight = tp::FusedDistanceOptions{}.strings_weight;
  o.heat_exponent = tp::FusedDistanceOptions{}.heat_exponent;
  return o;
}

tm_mlsd_distance_options mlsd_distance_defaults() {
  auto o = link_head<tm_mlsd_distance_options>(TM_OPTIONS_MLSD_DISTANCE);
  o.w_t = tp::MlsdDistanceOptions{}.w_t;
  o.w_s = tp::MlsdDistanceOptions{}.w_s;
  return o;
}

tm_strings_distance_options strings_distance_defaults() {
  auto o = link_head<tm_strings_distance_options>(TM_OPTIONS_STRINGS_DISTANCE);
  o.alpha = tp::StringDistanceOptions{}.alpha;
  return o;
}

tm_mrg_distance_options mrg_distance_defaults() {
  auto o = link_head<tm_mrg_distance_options>(TM_OPTIONS_MRG_DISTANCE);
  o.weight = tp::ReebDistanceOptions{}.weight;
  return o;
}

tm_treesha_describe_options treesha_describe_defaults() {
  auto o = link_head<tm_treesha_describe_options>(TM_OPTIONS_TREESHA_DESCRIBE);
  const tp::TreeShaOptions d;
  o.eigenpairs = d.eigenpairs;
  o.times = d.times;
  o.min_time_factor = d.min_time_factor;
  o.max_time_factor = d.max_time_factor;
  o.persistence = d.persistence;
  return o;
}

tm_treesha_distance_options treesha_distance_defaults() {
  auto o = link_head<tm_treesha_distance_options>(TM_OPTIONS_TREESHA_DISTANCE);
  const tp::GraphKernelOptions d;
  o.sigma_degree = d.sigma_degree;
  o.sigma_area = d.sigma_area;
  o.sigma_edge = d.sigma_edge;
  return o;
}

}  // namespace topomatch::capi

namespace {

const char* chain_name(Chain chain) {
  return chain == Chain::kDescribe ? "tm_describe_options" : "tm_distance_options";
}

template <class T, T OptionLinks::*Member>
bool read_link(const void* link, OptionLinks& links) {
  return read_options(static_cast<const T*>(link), links.*Member);
}

template <class T, T OptionLinks::*Member>
void write_link(void* link, const OptionLinks& values) {
  T* out = static_cast<T*>(link);
  T v = values.*Member;
  std::memcpy(&v.type, &out->type, sizeof v.type);
  std::memcpy(&v.next, &out->next, sizeof v.next);
  write_result(out, v);
}

#define TM_LINK(T, member, TYPE, chain)                                              \
  {                                                                                  \
    TYPE, chain, #TYPE, #T, Layouts<T>::ends[0], read_link<T, &OptionLinks::member>, \
        write_link<T, &OptionLinks::member>                                          \
  }

const LinkType kLinkTypes[] = {
    TM_LINK(tm_heat_describe_options, heat_describe, TM_OPTIONS_HEAT_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_bdla_describe_options, bdla_describe, TM_OPTIONS_BDLA_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_d2_describe_options, d2_describe, TM_OPTIONS_D2_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_mlsd_describe_options, mlsd_describe, TM_OPTIONS_MLSD_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_strings_describe_options, strings_describe, TM_OPTIONS_STRINGS_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_mrg_describe_options, mrg_describe, TM_OPTIONS_MRG_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_heat_distance_options, heat_distance, TM_OPTIONS_HEAT_DISTANCE, Chain::kDistance),
    TM_LINK(tm_fused_distance_options, fused_distance, TM_OPTIONS_FUSED_DISTANCE, Chain::kDistance),
    TM_LINK(tm_mlsd_distance_options, mlsd_distance, TM_OPTIONS_MLSD_DISTANCE, Chain::kDistance),
    TM_LINK(tm_strings_distance_options, strings_distance, TM_OPTIONS_STRINGS_DISTANCE, Chain::kDistance),
    TM_LINK(tm_mrg_distance_options, mrg_distance, TM_OPTIONS_MRG_DISTANCE, Chain::kDistance),
    TM_LINK(tm_treesha_describe_options, treesha_describe, TM_OPTIONS_TREESHA_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_treesha_distance_options, treesha_distance, TM_OPTIONS_TREESHA_DISTANCE, Chain::kDistance),
};
#undef TM_LINK

constexpr uint32_t kLinkTypeCount = sizeof kLinkTypes / sizeof kLinkTypes[0];
static_assert(kLinkTypeCount < 32, "OptionLinks::given holds a bit per type");

// The row of a type, or nullptr.
const LinkType* find_link_type(uint32_t type) {
  for (const LinkType& t : kLinkTypes)
    if (t.type == type) return &t;
  return nullptr;
}

}  // namespace

namespace topomatch::capi {

uint64_t link_type_mask() {
  uint64_t m = 0;
  for (const LinkType& t : kLinkTypes) m |= uint64_t{1} << t.type;
  return m;
}

bool read_links(const tm_context* ctx, Chain chain, const void* next, OptionLinks& links, ChainLinks* out,
                tm_status& status) {
  ChainLinks found;
  const char* name = chain_name(chain);
  for (; next; ++found.count) {
    if (found.count == kMaxOptionLinks) {
      status = report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s.next: a chain of more than %d links (a loop?)", name,
                      kMaxOptionLinks);
      return false;
    }
    tm_options_link head;
    std::memcpy(&head, next, sizeof head);
    const LinkType* t = find_link_type(head.type);
    if (!t) {
      status = report(ctx, TM_ERROR_INVALID_ARGUMENT,
                      "%s.next: link %d: unknown options type %u (this library reads tm_options_type 1 to %u; "
                      "tm_capabilities_info.options_types)",
                      name, found.count + 1, head.type, kLinkTypeCount);
      return false;
    }
    found.link[found.count] = next;
    found.type[found.count] = t;
    next = head.next;
  }
  for (int i = 0; i < found.count; ++i) {
    const LinkType& t = *found.type[i];
    if (t.chain != chain) {
      status =
          report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s.next: link %d: type %s (%s) belongs to %s.next, not to %s.next",
                 name, i + 1, t.type_name, t.struct_name, chain_name(t.chain), name);
      return false;
    }
    if (links.has(t.type)) {
      status =
          report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s.next: link %d: type %s given twice", name, i + 1, t.type_name);
      return false;
    }
    if (!t.read(found.link[i], links)) {
      uint32_t size = 0;
      std::memcpy(&size, found.link[i], sizeof size);
      status =
          report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s.struct_size %u is below the first release's %zu (use %s_init)",
                 t.struct_name, size, t.first_release, t.struct_name);
      return false;
    }
    links.given |= 1u << t.type;
  }
  if (out) *out = found;
  return true;
}

}  // namespace topomatch::capi

extern "C" {

tm_status tm_heat_describe_options_init(tm_heat_describe_options* options, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(options, struct_size, heat_describe_defaults(), "tm_heat_describe_options");
  TM_API_END(nullptr)
}

#define TM_LINK_INIT(T, defaults)                                \
  tm_status T##_init(T* options, size_t struct_size) noexcept {  \
    TM_API_BEGIN(nullptr)                                        \
    return write_defaults(options, struct_size, defaults(), #T); \
    TM_API_END(nullptr)                                          \
  }
TM_LINK_INIT(tm_bdla_describe_options, bdla_describe_defaults)
TM_LINK_INIT(tm_d2_describe_options, d2_describe_defaults)
TM_LINK_INIT(tm_mlsd_describe_options, mlsd_describe_defaults)
TM_LINK_INIT(tm_strings_describe_options, strings_describe_defaults)
TM_LINK_INIT(tm_mrg_describe_options, mrg_describe_defaults)
TM_LINK_INIT(tm_heat_distance_options, heat_distance_defaults)
TM_LINK_INIT(tm_fused_distance_options, fused_distance_defaults)
TM_LINK_INIT(tm_mlsd_distance_options, mlsd_distance_defaults)
TM_LINK_INIT(tm_strings_distance_options, strings_distance_defaults)
TM_LINK_INIT(tm_mrg_distance_options, mrg_distance_defaults)
TM_LINK_INIT(tm_treesha_describe_options, treesha_describe_defaults)
TM_LINK_INIT(tm_treesha_distance_options, treesha_distance_defaults)
#undef TM_LINK_INIT

}  // extern "C"
