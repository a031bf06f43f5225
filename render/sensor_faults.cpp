#include "render/sensor_faults.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pgt::render {
namespace {

// A separable Gaussian kernel of radius ceil(4 sigma), normalised to sum 1 (cut at 3 sigma its
// variance would be 2.7 % short of sigma^2; at 4 sigma, 0.1 %).
std::vector<float> gaussian_kernel(double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(4.0 * sigma)));
  std::vector<double> k(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) sum += k[static_cast<std::size_t>(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
  std::vector<float> out(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) out[i] = static_cast<float>(k[i] / sum);
  return out;
}

// Convolves a width x height float image with `kernel` along rows, then along columns; borders
// repeat the edge pixel.
void convolve(std::vector<float>& image, std::vector<float>& scratch, int width, int height, const std::vector<float>& kernel) {
  const int radius = static_cast<int>(kernel.size() / 2);
  scratch.resize(image.size());
  for (int v = 0; v < height; ++v) {
    const float* row = image.data() + static_cast<std::size_t>(v) * width;
    float* out = scratch.data() + static_cast<std::size_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      float acc = 0;
      for (int k = -radius; k <= radius; ++k) acc += kernel[static_cast<std::size_t>(k + radius)] * row[std::clamp(u + k, 0, width - 1)];
      out[u] = acc;
    }
  }
  for (int v = 0; v < height; ++v) {
    float* out = image.data() + static_cast<std::size_t>(v) * width;
    for (int u = 0; u < width; ++u) out[u] = 0;
    for (int k = -radius; k <= radius; ++k) {
      const float w = kernel[static_cast<std::size_t>(k + radius)];
      const float* in = scratch.data() + static_cast<std::size_t>(std::clamp(v + k, 0, height - 1)) * width;
      for (int u = 0; u < width; ++u) out[u] += w * in[u];
    }
  }
}

}  // namespace

void gaussian_blur(std::vector<float>& image, int width, int height, double sigma_px) {
  if (!(sigma_px >= 0) || !std::isfinite(sigma_px)) throw std::invalid_argument("gaussian_blur: sigma must be >= 0");
  if (image.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    throw std::invalid_argument("gaussian_blur: the image is not width x height");
  if (sigma_px == 0) return;
  std::vector<float> scratch;
  convolve(image, scratch, width, height, gaussian_kernel(sigma_px));
}

bool ImageFaults::any() const {
  return vignetting != 0 || blur_sigma_px != 0 || right_gain != 1 || right_offset_grey != 0 || read_noise_grey != 0 ||
         shot_noise_e_per_grey != 0;
}

std::optional<params::ParameterError> validate(const ImageFaults& f) {
  using params::ParameterError;
  const std::pair<const char*, double> fields[] = {
      {"vignetting", f.vignetting},           {"blur_sigma_px", f.blur_sigma_px},
      {"right_gain", f.right_gain},           {"right_offset_grey", f.right_offset_grey},
      {"read_noise_grey", f.read_noise_grey}, {"shot_noise_e_per_grey", f.shot_noise_e_per_grey}};
  for (const auto& [name, v] : fields)
    if (!std::isfinite(v)) return ParameterError{std::string("ImageFaults.") + name, "must be finite"};
  if (!(f.vignetting >= 0 && f.vignetting <= 1)) return ParameterError{"ImageFaults.vignetting", "must be in [0, 1]"};
  if (!(f.blur_sigma_px >= 0)) return ParameterError{"ImageFaults.blur_sigma_px", "must be >= 0"};
  if (!(f.right_gain > 0)) return ParameterError{"ImageFaults.right_gain", "must be > 0"};
  if (!(f.read_noise_grey >= 0)) return ParameterError{"ImageFaults.read_noise_grey", "must be >= 0"};
  if (!(f.shot_noise_e_per_grey >= 0))
    return ParameterError{"ImageFaults.shot_noise_e_per_grey", "must be >= 0 (0: no shot noise)"};
  return std::nullopt;
}

double vignetting_factor(const CameraRig& rig, double strength, double u, double v) {
  const double du = u - rig.principal_u(), dv = v - rig.principal_v();
  const double tan2 = (du * du + dv * dv) / (rig.focal_px * rig.focal_px);
  const double cos2 = 1.0 / (1.0 + tan2);  // cos^2 theta = 1 / (1 + tan^2 theta)
  return 1.0 - strength + strength * cos2 * cos2;
}

void apply_image_faults(const ImageFaults& faults, const CameraRig& rig, std::uint64_t seed, StereoFrame& frame) {
  if (auto error = validate(faults)) throw std::invalid_argument(error->text());
  if (!faults.any()) return;
  const int width = frame.width, height = frame.height;
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (width != rig.width || height != rig.height || frame.left.size() != n || frame.right.size() != n)
    throw std::invalid_argument("apply_image_faults: the frame's images are not the rig's " + std::to_string(rig.width) +
                                "x" + std::to_string(rig.height));

  std::vector<float> vignette;
  if (faults.vignetting > 0) {
    vignette.resize(n);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u)
        vignette[static_cast<std::size_t>(v) * width + u] = static_cast<float>(vignetting_factor(rig, faults.vignetting, u, v));
  }
  const std::vector<float> kernel = faults.blur_sigma_px > 0 ? gaussian_kernel(faults.blur_sigma_px) : std::vector<float>();
  const bool noise = faults.read_noise_grey > 0 || faults.shot_noise_e_per_grey > 0;
  const float read_var = static_cast<float>(faults.read_noise_grey * faults.read_noise_grey);
  const float inv_gain = faults.shot_noise_e_per_grey > 0 ? static_cast<float>(1.0 / faults.shot_noise_e_per_grey) : 0.0f;

  // The run's seed and a tag of this use, so the stream is not that of any other generator seeded
  // from the same number.
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), 0x5e75u, 0xfa17u};
  std::mt19937 generator(sequence);
  std::normal_distribution<float> unit_normal(0.0f, 1.0f);

  std::vector<float> image(n), scratch;
  for (const bool right : {false, true}) {
    std::vector<std::uint8_t>& grey = right ? frame.right : frame.left;
    for (std::size_t i = 0; i < n; ++i) image[i] = grey[i];
    if (!vignette.empty())
      for (std::size_t i = 0; i < n; ++i) image[i] *= vignette[i];
    if (!kernel.empty()) convolve(image, scratch, width, height, kernel);
    if (right && (faults.right_gain != 1 || faults.right_offset_grey != 0)) {
      const auto gain = static_cast<float>(faults.right_gain), offset = static_cast<float>(faults.right_offset_grey);
      for (float& x : image) x = gain * x + offset;
    }
    if (noise) {
      // Shot noise variance I / g (I >= 0) plus read noise variance: one Gaussian draw per pixel.
      for (float& x : image) x += std::sqrt(read_var + std::max(x, 0.0f) * inv_gain) * unit_normal(generator);
    }
    for (std::size_t i = 0; i < n; ++i) grey[i] = static_cast<std::uint8_t>(std::clamp(std::nearbyint(image[i]), 0.0f, 255.0f));
  }
}

}  // namespace pgt::render
