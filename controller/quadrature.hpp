#pragma once
/// 5-point Gauss-Legendre quadrature on [0, 1]: exact for polynomials up to degree 9.

#include <array>

namespace twistbench {

inline constexpr std::array<double, 5> kGaussNodes = {
    0.5 - 0.4530899229693320, 0.5 - 0.2692346550528416, 0.5, 0.5 + 0.2692346550528416,
    0.5 + 0.4530899229693320};
inline constexpr std::array<double, 5> kGaussWeights = {0.1184634425365418, 0.2393143352496832,
                                                        0.2844444444444444, 0.2393143352496832,
                                                        0.1184634425365418};

}  // namespace twistbench
