#pragma once
// From the reconstruction (paper section VIII) to the object layer's measurements: the bird's-eye
// cells of each reconstructed obstacle's stereo points. The obstacles include points beyond the
// tracking grid (the polar grid reaches farther and wider), so a car is measured before it enters
// the grid.
#include <vector>

#include "tracker/objects/box_fit.h"
#include "tracker/reconstruction/augmented_point.h"
#include "tracker/reconstruction/reconstruction.h"

namespace pgt::objects {

// One cluster per reconstructed obstacle (index = obstacle index), its points binned on cell_m.
std::vector<Cluster> clusters_from_reconstruction(const std::vector<recon::AugmentedPoint>& points,
                                                  const recon::ReconstructionResult& result, double cell_m);

}  // namespace pgt::objects
