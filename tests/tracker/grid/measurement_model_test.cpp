#include "tracker/grid/measurement_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synthetic_world.h"

namespace pgt::grid {
namespace {

TEST(StereoUncertainty, SigmaZAndXFollowEquations15And16) {
  // sigma_z = z^2 sigma_d / (b f); sigma_x = x sigma_z / z.
  EXPECT_NEAR(stereo_sigma_z(10.0, 0.3, 600.0, 0.25), 100.0 * 0.25 / 180.0, 1e-12);
  EXPECT_NEAR(stereo_sigma_z(40.0, 0.3, 600.0, 0.25), 1600.0 * 0.25 / 180.0, 1e-12);
  EXPECT_NEAR(stereo_sigma_z(20.0, 0.5, 800.0, 0.5), 400.0 * 0.5 / 400.0, 1e-12);
  EXPECT_NEAR(stereo_sigma_x(3.0, 10.0, 0.2), 0.06, 1e-12);
  EXPECT_NEAR(stereo_sigma_x(-3.0, 10.0, 0.2), 0.06, 1e-12);
  EXPECT_EQ(stereo_sigma_x(3.0, 0.0, 0.2), 0.0);
}

TEST(StereoUncertainty, GridSigmasFollowEquation17AtSeveralCells) {
  TrackerConfig config;  // 400 x 128 cells of 0.1 m, b = 0.3 m, f = 600 px, sigma_d = 0.25 px
  const MeasurementModel model(config);
  const GridGeometry& g = config.grid;
  for (const auto& [row, col] : std::vector<std::pair<int, int>>{{0, 64}, {50, 0}, {200, 100}, {399, 127}, {123, 17}}) {
    const double z = 0.1 * row + 0.05, x = -6.4 + 0.1 * col + 0.05;
    const double sigma_z = z * z * 0.25 / (0.3 * 600.0);
    const double sigma_x = std::abs(x) * sigma_z / z;
    const int cell = row * g.cols + col;
    EXPECT_NEAR(model.sigma_row(cell), sigma_z / 0.1, 1e-4 * (1 + sigma_z / 0.1)) << row << "," << col;
    EXPECT_NEAR(model.sigma_col(cell), sigma_x / 0.1, 1e-4 * (1 + sigma_x / 0.1)) << row << "," << col;
    EXPECT_EQ(model.half_rows(cell), std::lround(sigma_z / 0.1));
    EXPECT_EQ(model.half_cols(cell), std::lround(sigma_x / 0.1));
  }
  // Row 200 (z = 20.05 m): sigma_z = 0.5583 m, 5.58 cells; the window spans 2*6+1 rows.
  EXPECT_EQ(model.half_rows(200 * g.cols + 64), 6);
}

// Eq. 18 against a brute-force window count, on random grids, with windows large enough that
// most of them are clipped by a border.
TEST(DensityCue, EqualsBruteForceWindowCountIncludingBorders) {
  TrackerConfig config;
  config.grid.rows = 60;
  config.grid.cols = 40;
  config.grid.cell_size_m = 0.5;
  config.grid.x_min_m = -10.0;
  config.baseline_m = 0.12;
  config.focal_px = 300.0;
  config.min_window_half_cols = 1;
  config.use_visibility = false;
  MeasurementModel model(config);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    MeasurementGrid m(config.grid);
    std::bernoulli_distribution occupied(0.05 + 0.1 * trial);
    for (auto& o : m.occupied) o = occupied(rng) ? 1 : 0;
    MeasurementWeights w;
    model.compute(m, w);
    const GridGeometry& g = config.grid;
    for (int r = 0; r < g.rows; ++r) {
      for (int c = 0; c < g.cols; ++c) {
        const int cell = r * g.cols + c;
        int count = 0, area = 0;
        for (int rr = r - model.half_rows(cell); rr <= r + model.half_rows(cell); ++rr) {
          for (int cc = c - model.half_cols(cell); cc <= c + model.half_cols(cell); ++cc) {
            if (rr < 0 || rr >= g.rows || cc < 0 || cc >= g.cols) continue;
            ++area;
            count += m.occupied[static_cast<std::size_t>(rr * g.cols + cc)];
          }
        }
        ASSERT_FLOAT_EQ(w.p_occupied[static_cast<std::size_t>(cell)], static_cast<float>(count) / area)
            << "trial " << trial << " cell " << r << "," << c;
      }
    }
  }
}

TEST(DensityCue, SeedModelWeightsAreTheCueAndItsComplement) {
  TrackerConfig config;
  config.use_visibility = config.use_distance_cue = false;
  config.likelihood_floor = 0.0;
  MeasurementModel model(config);
  std::mt19937 rng(3);
  std::mt19937 spread_rng(4);
  const auto m = testing::stereo_measurement(config.grid, {{1.0, 20.0, 1.8, 4.0}}, {}, spread_rng);
  MeasurementWeights w;
  model.compute(m, w);
  for (std::size_t i = 0; i < w.p_occupied.size(); ++i) {
    ASSERT_FLOAT_EQ(w.w_occupied[i], w.p_occupied[i]);    // eq. 9 with eq. 18
    ASSERT_FLOAT_EQ(w.w_free[i], 1.0f - w.p_occupied[i]);  // eq. 10 with eq. 19
  }
}

// The plain 8SSEDT (branches, packed sites), kept as the reference of the branch-free one.
void reference_8ssedt(const MeasurementGrid& m, std::vector<std::int16_t>& nr,
                                std::vector<std::int16_t>& nc) {
  const int rows = m.geometry.rows, cols = m.geometry.cols;
  // Padded by one cell of "no obstacle" so that the raster passes need no bounds checks; each
  // entry holds the nearest obstacle as row << 16 | col, or -1.
  const int stride = cols + 2;
  std::vector<std::int32_t> site(static_cast<std::size_t>((rows + 2) * stride), -1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (m.occupied[static_cast<std::size_t>(r * cols + c)]) site[static_cast<std::size_t>((r + 1) * stride + c + 1)] = (r << 16) | c;
  auto relax = [&](std::int32_t& best, int r, int c, std::int32_t candidate) {
    if (candidate < 0) return;
    const int dr = r - (candidate >> 16), dc = c - (candidate & 0xffff);
    if (best >= 0) {
      const int br = r - (best >> 16), bc = c - (best & 0xffff);
      if (br * br + bc * bc <= dr * dr + dc * dc) return;
    }
    best = candidate;
  };
  for (int r = 0; r < rows; ++r) {
    std::int32_t* row = site.data() + (r + 1) * stride + 1;
    const std::int32_t* above = row - stride;
    for (int c = 0; c < cols; ++c) {
      relax(row[c], r, c, above[c - 1]);
      relax(row[c], r, c, above[c]);
      relax(row[c], r, c, above[c + 1]);
      relax(row[c], r, c, row[c - 1]);
    }
    for (int c = cols - 1; c >= 0; --c) relax(row[c], r, c, row[c + 1]);
  }
  for (int r = rows - 1; r >= 0; --r) {
    std::int32_t* row = site.data() + (r + 1) * stride + 1;
    const std::int32_t* below = row + stride;
    for (int c = cols - 1; c >= 0; --c) {
      relax(row[c], r, c, below[c + 1]);
      relax(row[c], r, c, below[c]);
      relax(row[c], r, c, below[c - 1]);
      relax(row[c], r, c, row[c + 1]);
    }
    for (int c = 0; c < cols; ++c) relax(row[c], r, c, row[c - 1]);
  }
  const auto n = static_cast<std::size_t>(rows * cols);
  nr.resize(n);
  nc.resize(n);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::int32_t s = site[static_cast<std::size_t>((r + 1) * stride + c + 1)];
      const auto i = static_cast<std::size_t>(r * cols + c);
      nr[i] = static_cast<std::int16_t>(s < 0 ? -1 : s >> 16);
      nc[i] = static_cast<std::int16_t>(s < 0 ? -1 : s & 0xffff);
    }
  }
}

TEST(DistanceCue, NearestObstacleMatchesPlain8SSEDT) {
  GridGeometry g;
  g.rows = 120;
  g.cols = 70;
  std::mt19937 rng(5);
  for (double density : {0.0, 0.001, 0.03, 0.3}) {
    std::bernoulli_distribution occupied(density);
    MeasurementGrid m(g);
    for (auto& o : m.occupied) o = occupied(rng) ? 1 : 0;
    std::vector<std::int16_t> nr, nc, ref_r, ref_c;
    nearest_obstacle_transform(m, nr, nc);
    reference_8ssedt(m, ref_r, ref_c);
    EXPECT_EQ(nr, ref_r) << "density " << density;
    EXPECT_EQ(nc, ref_c) << "density " << density;
  }
}

TEST(DistanceCue, NearestObstacleMatchesBruteForce) {
  GridGeometry g;
  g.rows = 80;
  g.cols = 50;
  std::mt19937 rng(11);
  for (double density : {0.002, 0.02, 0.1}) {
    std::bernoulli_distribution occupied(density);
    MeasurementGrid m(g);
    for (auto& o : m.occupied) o = occupied(rng) ? 1 : 0;
    std::vector<std::int16_t> nr, nc;
    nearest_obstacle_transform(m, nr, nc);
    int exact = 0;
    for (int r = 0; r < g.rows; ++r) {
      for (int c = 0; c < g.cols; ++c) {
        const auto i = static_cast<std::size_t>(r * g.cols + c);
        int nearest2 = -1;
        for (int rr = 0; rr < g.rows; ++rr)
          for (int cc = 0; cc < g.cols; ++cc)
            if (m.occupied[static_cast<std::size_t>(rr * g.cols + cc)]) {
              const int d2 = (r - rr) * (r - rr) + (c - cc) * (c - cc);
              if (nearest2 < 0 || d2 < nearest2) nearest2 = d2;
            }
        ASSERT_GE(nr[i], 0);
        ASSERT_TRUE(m.occupied[static_cast<std::size_t>(nr[i] * g.cols + nc[i])]);  // it names an obstacle
        const int found2 = (r - nr[i]) * (r - nr[i]) + (c - nc[i]) * (c - nc[i]);
        // 8SSEDT is exact almost everywhere and otherwise off by a fraction of a cell.
        ASSERT_LE(std::sqrt(found2) - std::sqrt(nearest2), 0.5) << r << "," << c;
        exact += found2 == nearest2;
      }
    }
    EXPECT_GE(exact, g.cell_count() * 99 / 100) << "density " << density;
  }
}

TEST(DistanceCue, IsOneOnObstaclesAndGaussianAroundThem) {
  TrackerConfig config;
  config.use_visibility = false;
  MeasurementModel model(config);
  MeasurementGrid m(config.grid);
  const int row = 200, col = 64, cols = config.grid.cols;
  m.occupied[static_cast<std::size_t>(row * cols + col)] = 1;
  MeasurementWeights w;
  model.compute(m, w);
  EXPECT_FLOAT_EQ(w.p_distance[static_cast<std::size_t>(row * cols + col)], 1.0f);
  const int cell = (row + 3) * cols + col;
  const double sr = model.sigma_row(cell);
  EXPECT_NEAR(w.p_distance[static_cast<std::size_t>(cell)], std::exp(-0.5 * 9 / (sr * sr)), 1e-5);
  EXPECT_FLOAT_EQ(w.p_distance[static_cast<std::size_t>(row * cols + col + 1)], std::exp(-0.5f * 4.0f));  // sigma_col floor 0.5
  // A narrower Gaussian: half the width, so three rows away is as unlikely as six were.
  config.distance_cue_sigma_scale = 0.5;
  MeasurementModel narrow(config);
  narrow.compute(m, w);
  EXPECT_NEAR(w.p_distance[static_cast<std::size_t>(cell)], std::exp(-0.5 * 9 / (0.25 * sr * sr)), 1e-5);
}

// The cue of every cell, bit for bit, from the nearest obstacle site and the cell's spreads (with
// exp from the C library), on a grid whose width is not a multiple of the vector width.
TEST(DistanceCue, IsExactlyTheGaussianOfTheNearestSite) {
  TrackerConfig config;
  config.grid.rows = 120;
  config.grid.cols = 70;
  config.use_visibility = false;
  const GridGeometry& g = config.grid;
  MeasurementModel model(config);
  std::mt19937 rng(13);
  for (double density : {0.0, 0.005, 0.05}) {
    std::bernoulli_distribution occupied(density);
    MeasurementGrid m(g);
    for (auto& o : m.occupied) o = occupied(rng) ? 1 : 0;
    MeasurementWeights w;
    model.compute(m, w);
    std::vector<std::int16_t> nr, nc;
    nearest_obstacle_transform(m, nr, nc);
    for (int cell = 0; cell < g.cell_count(); ++cell) {
      const auto i = static_cast<std::size_t>(cell);
      float expected = 0.0f;
      if (nr[i] >= 0) {
        const float sr = std::max(0.5f, model.sigma_row(cell)), sc = std::max(0.5f, model.sigma_col(cell));
        const float dr = static_cast<float>(cell / g.cols - nr[i]) / sr;
        const float dc = static_cast<float>(cell % g.cols - nc[i]) / sc;
        const float q = dr * dr + dc * dc;
        expected = q < 40.0f ? std::exp(-0.5f * q) : 0.0f;
      }
      ASSERT_EQ(w.p_distance[i], expected) << "density " << density << " cell " << cell;
    }
  }
}

// With cell_start only the cells holding particles or a raw obstacle are weighted, exactly as a
// full computation weighs them; the others keep the defaults, also when the same output is passed
// again for another frame.
TEST(MeasurementModel, NeededCellsEqualTheFullComputationAndTheRestTheDefaults) {
  TrackerConfig config;  // journal model
  config.grid.rows = 100;
  config.grid.cols = 60;
  const GridGeometry& g = config.grid;
  MeasurementModel model(config), full_model(config);
  std::mt19937 rng(17);
  MeasurementWeights w, full;
  for (int frame = 0; frame < 4; ++frame) {
    std::bernoulli_distribution occupied(0.03), in_view(0.95), holds(0.2 * frame);
    MeasurementGrid m(g);
    for (auto& o : m.occupied) o = occupied(rng) ? 1 : 0;
    if (frame % 2 == 1) {
      m.in_view.resize(m.occupied.size());
      for (auto& v : m.in_view) v = in_view(rng) ? 1 : 0;
    }
    std::vector<std::uint32_t> cell_start(static_cast<std::size_t>(g.cell_count()) + 1, 0);
    for (std::size_t i = 0; i < m.occupied.size(); ++i) cell_start[i + 1] = cell_start[i] + (holds(rng) ? 3 : 0);
    model.compute(m, w, cell_start.data());
    full_model.compute(m, full);
    for (std::size_t i = 0; i < m.occupied.size(); ++i) {
      const bool needed = m.occupied[i] || cell_start[i + 1] > cell_start[i];
      ASSERT_EQ(w.p_occupied[i], needed ? full.p_occupied[i] : 0.0f) << "frame " << frame << " cell " << i;
      ASSERT_EQ(w.p_distance[i], needed ? full.p_distance[i] : 0.0f) << "frame " << frame << " cell " << i;
      ASSERT_EQ(w.w_occupied[i], needed ? full.w_occupied[i] : 0.5f) << "frame " << frame << " cell " << i;
      ASSERT_EQ(w.w_free[i], needed ? full.w_free[i] : 0.5f) << "frame " << frame << " cell " << i;
      ASSERT_EQ(w.observable[i], needed ? full.observable[i] : 1) << "frame " << frame << " cell " << i;
    }
  }
}

TEST(Visibility, CellsBehindTheFirstObstacleCarryNoInformation) {
  TrackerConfig config;  // journal model
  MeasurementModel model(config);
  // A wall 2 m wide at 10 m straight ahead of the camera.
  const auto m = testing::ideal_measurement(config.grid, {{0.0, 10.0, 2.0, 0.1}});
  MeasurementWeights w;
  model.compute(m, w);
  const GridGeometry& g = config.grid;
  auto at = [&](double x, double z) { return static_cast<std::size_t>(*g.cell_of(x, z)); };
  EXPECT_EQ(w.observable[at(0.0, 20.0)], 0);  // in the shadow
  EXPECT_FLOAT_EQ(w.w_occupied[at(0.0, 20.0)], 0.5f);
  EXPECT_FLOAT_EQ(w.w_free[at(0.0, 20.0)], 0.5f);
  EXPECT_EQ(w.observable[at(1.9, 20.0)], 0);   // the shadow widens with range: +-2 m at 20 m
  EXPECT_EQ(w.observable[at(2.6, 20.0)], 1);   // beside it
  EXPECT_EQ(w.observable[at(0.0, 9.0)], 1);    // in front of the wall
  EXPECT_EQ(w.observable[at(0.0, 10.0)], 1);   // the wall itself was seen
  EXPECT_LT(w.w_occupied[at(2.6, 20.0)], 0.05f);  // free, observed
  // The same grid without the visibility model observes everything.
  config.use_visibility = false;
  MeasurementModel seed(config);
  seed.compute(m, w);
  EXPECT_EQ(w.observable[at(0.0, 20.0)], 1);
  EXPECT_LT(w.w_occupied[at(0.0, 20.0)], 0.05f);
}

TEST(Visibility, CellsOutOfViewCarryNoInformation) {
  TrackerConfig config;
  MeasurementModel model(config);
  MeasurementGrid m(config.grid);
  m.in_view.assign(m.occupied.size(), 1);
  m.in_view[5] = 0;
  MeasurementWeights w;
  model.compute(m, w);
  EXPECT_EQ(w.observable[5], 0);
  EXPECT_FLOAT_EQ(w.w_occupied[5], 0.5f);
  EXPECT_EQ(w.observable[6], 1);
}

TEST(MeasurementModel, RejectsGridOfAnotherSize) {
  TrackerConfig config;
  MeasurementModel model(config);
  GridGeometry other;
  other.rows = 10;
  MeasurementWeights w;
  EXPECT_THROW(model.compute(MeasurementGrid(other), w), std::invalid_argument);
}

}  // namespace
}  // namespace pgt::grid
