#pragma once
// The particle grid tracker: one cycle per frame of the paper's Fig. 1, prediction (eq. 3-8),
// measurement-based weighting (eq. 9-14), resampling (algorithm Resample), continuous
// initialisation (section VII), administrative removal and the cell estimates (eq. 1-2).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tracker/grid/cell_estimates.h"
#include "tracker/grid/ego_motion.h"
#include "tracker/grid/measurement.h"
#include "tracker/grid/measurement_model.h"
#include "tracker/grid/particles.h"
#include "tracker/grid/random.h"
#include "tracker/grid/tracker_config.h"
#include "tracker/grid/velocity_hint.h"

namespace pgt::grid {

// Resampling of one cell (eq. 11-14 and the algorithm Resample): each of the n_oc particles is
// duplicated Int(f_C) times plus once with probability Frac(f_C) when f_C > 1, or kept with
// probability f_C when f_C < 1, where f_C = P_OC N_C / N_OC. Writes the survivors and copies to
// out (capacity 2 * N_C) and returns how many; more than N_C is not capped here. n_oc must be in
// [1, N_C]. (In the tracker, copies inherit the age.)
int resample_cell(const Particle* particles, int n_oc, float w_occupied, float w_free,
                  int particles_per_cell, Rng& rng, Particle* out);

// Eq. 13.
inline double posterior_occupied(int n_oc, int particles_per_cell, double w_occupied, double w_free) {
  const double occ = w_occupied * n_oc, free = w_free * (particles_per_cell - n_oc);
  return occ + free > 0.0 ? occ / (occ + free) : static_cast<double>(n_oc) / particles_per_cell;
}

// The prediction's code paths, one particle at a time or eight in AVX2 registers: both give the
// same particles bit for bit. By default the fastest the CPU has runs; tests and benchmarks may
// force the other (where the CPU lacks it, the fastest).
enum class PredictionPath { kFastest, kPortable, kAvx2 };
void force_prediction_path(PredictionPath path);
bool prediction_path_available(PredictionPath path);

struct CycleStats {
  std::size_t predicted = 0;        // particles after prediction, inside the grid
  std::size_t left_grid = 0;        // removed by prediction (outside the grid)
  std::size_t over_capacity = 0;    // administrative removal: cells over N_C
  std::size_t resampled = 0;        // after resampling
  std::size_t initialised = 0;      // created by continuous initialisation (or births)
  std::size_t not_surviving = 0;    // third model: removed from cells without information (p_S)
  std::size_t total = 0;            // at the end of the cycle
  // Wall time of the cycle's phases (steady clock), ms: the prediction with the per-cell counts,
  // the sort by cell, the measurement model's weights, and resampling with the initialisation
  // and the estimates. (The benchmarks report them; nothing depends on them.)
  double predict_ms = 0, sort_ms = 0, weights_ms = 0, resample_ms = 0;
};

class ParticleGrid {
 public:
  // config must pass validate() (else std::invalid_argument with its text). rng: the generator
  // every draw of the tracker comes from, owned and seeded by the caller (the pipeline: with
  // config.seed), so that a seeded run repeats; it must outlive the tracker. The per-particle
  // lanes are seeded from it here, the scalar draws of every cycle taken from it.
  ParticleGrid(const TrackerConfig& config, Rng& rng);

  // One tracking cycle for a new frame: ego-motion since the previous frame, then its measurement.
  // Throws std::invalid_argument on non-finite odometry, dt <= 0 or a grid of the wrong size.
  const CellEstimates& step(const MeasurementGrid& measurement, const Odometry& odometry);

  const TrackerConfig& config() const { return config_; }
  const CellEstimates& estimates() const { return estimates_; }
  const MeasurementWeights& weights() const { return weights_; }
  ParticleView particles() const { return {population_.data(), count_}; }
  // Particle i's age: the cycles it survived since its initialisation (0 in its first cycle).
  std::uint32_t age(std::size_t i) const { return cycle_ - births_[i]; }
  const CycleStats& stats() const { return stats_; }
  const MeasurementModel& measurement_model() const { return model_; }

  // Feedback from above the grid (beyond the paper; off unless the caller asks): each particle
  // inside a hint's box has, with probability `fraction`, its velocity redrawn from the hint's
  // normal distribution; position and age are kept. The cell estimates are the last step's until
  // the next step. Draws come from the tracker's generator, so a seeded run still repeats.
  void steer(const std::vector<VelocityHint>& hints, double fraction);

  // For tests and replays: replace the population, all of age 0 (cells are recomputed on the next
  // step).
  void set_particles(std::vector<Particle> particles);

 private:
  void predict(const Odometry& odometry);
  void diffuse_along_track(double dt_s);  // third model: manoeuvre-aware process noise
  void sort_by_cell(const MeasurementGrid& measurement);  // groups the particles' indices by cell
  // Resampling (eq. 9-14, the algorithm Resample) with the administrative removal, and the
  // continuous initialisation (section VII), cell by cell into the next population.
  void resample_and_initialise(const MeasurementGrid& measurement);
  void estimate_cells();  // eq. 1-2 for the cells resample_and_initialise wrote, and the clearing of the rest
  // Third model: whether a cell's estimated velocity exceeds dynamic_sigma_factor standard
  // deviations of what stereo noise alone gives a track of duration_s (tracker_config.h).
  bool stands_out_of_stereo_noise(std::uint32_t cell, double duration_s) const;

  // One cell's particles in the population after resampling and initialisation.
  struct CellRun {
    std::uint32_t cell, begin, count;
    // Eq. 2's sums are taken about this velocity: the cell's first predicted particle's, or its
    // first new one's.
    float ref_vx_mps, ref_vz_mps;
  };

  TrackerConfig config_;
  MeasurementModel model_;
  Rng& rng_;         // the scalar draws (subsets, initialisation): the caller's generator
  RngLanes lanes_;   // the per-particle draws (diffusion, resampling), seeded from rng_
  // The buffers only grow (geometrically), so a steady scene allocates and zero-fills nothing.
  // A particle's age is not stored but its birth, the cycle that created it (age = cycle_ - birth),
  // so that no pass writes ages; births_ runs beside population_.
  std::vector<Particle> population_;  // the first count_ are the particles, sorted by cell after a cycle
  std::vector<std::uint32_t> births_;
  std::size_t count_ = 0;
  // The sort moves indices, not particles: source_ lists the predicted particles grouped by cell,
  // and resampling reads them through it into the next population (then swapped in).
  std::vector<std::uint32_t> source_;
  std::vector<Particle> next_population_;
  std::vector<std::uint32_t> next_births_;
  std::vector<std::uint32_t> cell_start_;   // first particle of each cell in source_ (cell_count + 1)
  std::vector<std::uint32_t> cell_counts_;  // particles per cell after prediction (+ the removed)
  std::vector<std::uint32_t> active_cells_;  // cells with particles or a raw obstacle, in order
  std::vector<std::uint32_t> slot_;         // each predicted particle's cell, cell_count outside the grid
  std::vector<std::uint32_t> rank_;         // each predicted particle's rank within its new cell
  std::vector<CellRun> cell_runs_;           // this cycle's, in cell order
  std::vector<CellRun> previous_cell_runs_;  // the last cycle's, whose other cells are cleared
  std::vector<std::uint32_t> estimate_stamp_;  // per cell: the cycle that last wrote its estimates
  std::uint32_t cycle_ = 0;  // (wraps after 2^32 cycles, as ages do)
  double dt_s_ = 0.05;       // the last frame's period
  double ego_speed_mps_ = 0;  // the last frame's odometry speed (init_vz_around_ego)
  MeasurementWeights weights_;
  CellEstimates estimates_;
  CycleStats stats_;
};

}  // namespace pgt::grid
