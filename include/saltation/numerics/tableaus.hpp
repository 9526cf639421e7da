#pragma once
// Butcher tableaus of the embedded Runge-Kutta pairs of numerics/stepper.hpp (docs/flight.md).
// Each: `stages` S with the FSAL stage last (row S - 1 of `a` is the solution's weights b), stage nodes `c`,
// `e` = b - b_hat (the error estimate), the controller's exponent 1/(q+1) - 0.75 beta for the embedded order q,
// and its dense output. Rows of `a` past S - 1 are the extra stages of the dense output.
// tests/numerics/test_integrator.cpp checks the order conditions of every tableau.
#include <cstddef>

namespace saltation::tableau {

// Dormand & Prince (1980), J. Comput. Appl. Math. 6:19-26; dense output of Shampine (1986) in Hairer's form.
struct DormandPrince54 {
  static constexpr std::size_t stages = 7, extra_stages = 0, order = 5, embedded_order = 4, dense_order = 4;
  static constexpr bool hermite_dense = true;  // the dense output from d (numerics/stepper.hpp, HermiteDense)
  static constexpr double controller_exponent = 0.17;
  static constexpr double c[7] = {0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
  static constexpr double a[7][7] = {
      {},
      {1.0 / 5},
      {3.0 / 40, 9.0 / 40},
      {44.0 / 45, -56.0 / 15, 32.0 / 9},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
      {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static constexpr double e[7] = {71.0 / 57600, 0.0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525,
                                  -1.0 / 40};
  static constexpr double d[7] = {-12715105075.0 / 11282082432.0, 0.0, 87487479700.0 / 32700410799.0,
                                  -10690763975.0 / 1880347072.0, 701980252875.0 / 199316789632.0,
                                  -1453857185.0 / 822651844.0, 69997945.0 / 29380423.0};
};

// Tsitouras (2011), Comput. Math. Appl. 62:770-775, with its free 4th-order interpolant (Table 2 of the paper,
// expanded in powers of theta: b_s(theta) = sum_j r[s][j] theta^(j+1)). Coefficients to double precision.
struct Tsitouras54 {
  static constexpr std::size_t stages = 7, extra_stages = 0, order = 5, embedded_order = 4, dense_order = 4;
  static constexpr bool hermite_dense = false;  // the dense output from r (PolynomialDense)
  static constexpr std::size_t dense_degree = 4;
  static constexpr double controller_exponent = 0.17;
  static constexpr double c[7] = {0.0, 0.161, 0.327, 0.9, 0.9800255409045097, 1.0, 1.0};
  static constexpr double a[7][7] = {
      {},
      {0.161},
      {-0.008480655492356989, 0.335480655492357},
      {2.8971530571054935, -6.359448489975075, 4.3622954328695815},
      {5.325864828439257, -11.748883564062828, 7.4955393428898365, -0.09249506636175525},
      {5.86145544294642, -12.92096931784711, 8.159367898576159, -0.071584973281401, -0.028269050394068383},
      {0.09646076681806523, 0.01, 0.4798896504144996, 1.379008574103742, -3.290069515436081, 2.324710524099774}};
  static constexpr double e[7] = {0.0017800110522257772, 0.0008164344596567469, -0.007880878010261995,
                                  0.1447110071732629,   -0.5823571654525552,   0.45808210592918697,
                                  -0.015151515151515152};
  static constexpr double r[7][4] = {{1.0, -2.763706197274826, 2.9132554618219126, -1.0530884977290216},
                                     {0.0, 0.13169999999999998, -0.2234, 0.1017},
                                     {0.0, 3.9302962368947516, -5.941033872131505, 2.490627285651253},
                                     {0.0, -12.411077166933676, 30.33818863028232, -16.548102889244902},
                                     {0.0, 37.50931341651104, -88.1789048947664, 47.37952196281928},
                                     {0.0, -27.896526289197286, 65.09189467479366, -34.87065786149661},
                                     {0.0, 1.5, -4.0, 2.5}};
};

// Verner's "efficient" 6(5) pair with FSAL (Verner 2010, Numer. Algorithms 53:383-396; coefficients of his
// web page, to double precision) and his 6th-order interpolant, whose three extra stages (rows 9-11) are
// evaluated with every attempt (numerics/stepper.hpp). The first column is c - (the row's other
// entries), in exact arithmetic, then rounded: with the weights' size (b_7 ~ -176, b_8 ~ 172) the row sums of
// the rounded rationals missed c by 2e-14, which left b.c - 1/2 = -7e-12 and a global error floor of ~5e-11.
struct Verner65 {
  static constexpr std::size_t stages = 9, extra_stages = 3, order = 6, embedded_order = 5, dense_order = 6;
  static constexpr bool hermite_dense = false;
  static constexpr std::size_t dense_degree = 6;
  static constexpr double controller_exponent = 1.0 / 6 - 0.75 * 0.04;
  static constexpr double c[12] = {0.0, 0.06, 0.09593333333333333, 0.1439, 0.4973, 0.9725, 0.9995, 1.0, 1.0,
                                   0.5, 0.828, 0.28};
  static constexpr double a[12][12] = {
      {},
      {0.06},
      {0.019239962962962962, 0.07669337037037037},
      {0.035975, 0.0, 0.107925},
      {1.3186834152331484, 0.0, -5.042058063628562, 4.220674648395414},
      {-41.87259166432749, 0.0, 159.43256216313748, -122.11921356501004, 5.531743066200053},
      {-54.430156935316525, 0.0, 207.06725136501848, -158.61081378459, 6.991816585950242, -0.01859723106220323},
      {-54.663741787281964, 0.0, 207.95280625538936, -159.2889574744995, 7.018743740796944, -0.018338785905045722,
       -0.0005119484997882099},
      {0.034389578683556576, 0.0, 0.0, 0.25826245556335037, 0.4209371189673537, 4.40539646966931,
       -176.48311902429865, 172.36413340141507},
      {0.01652415901357279, 0.0, 0.0, 0.3053128187514179, 0.2071200938201979, -1.293879140655123,
       57.11988411588149, -55.87979207510932, 0.024830028297766014},
      {0.03815008181862816, 0.0, 0.0, 0.2502358252513705, 0.3249441447817608, 1.8224606658327962,
       -67.7137233269262, 66.03587911808127, -0.0363881087495127, 0.106441599909888},
      {0.11178168039672759, 0.0, 0.0, 0.025757505109345213, 3.785140856363646, 92.34088993695727,
       -3819.461508432344, 3732.492711530704, -1.0756940209963033, -3.231539970732086, -4.707539085458635}};
  static constexpr double e[9] = {-0.008623404282200854, 0.0, 0.0, 0.019434029953152708, -0.028450072588037983,
                                  2.1097110610652914,    -103.45854289996397, 101.39980461914912,
                                  -0.03333333333333333};
  static constexpr double r[12][6] = {
      {1.0, -7.778593856495576, 27.0524385722671, -45.780190114576975, 36.723777410436384, -11.183042432947357},
      {},
      {},
      {0.0, 16.632102138279762, -86.25583404770623, 171.73305461826962, -149.67744091315947, 47.826380659879696},
      {0.0, 27.10835046149758, -140.58676162962996, 279.90447579689163, -243.95644583707966, 77.95131832728772},
      {0.0, 283.70753264670356, -1471.3371557366656, 2929.3928569314394, -2553.17199842168, 815.8141610498723},
      {0.0, -11365.512865164834, 58942.74718938947, -117353.43045697975, 102281.77209230464, -32682.059078573824},
      {0.0, 11100.250191051131, -57567.067013355576, 114614.48808378985, -99894.591091309, 31919.283963225014},
      {0.0, -3.0022825150732126, 14.946122435958785, -27.826954732510288, 21.824672217437076, -5.941557405812358},
      {0.0, -19.610347376201034, 93.13370014508226, -165.3493635542416, 129.73901617804057, -37.91300539268019},
      {0.0, -18.23029074639409, 96.74593449012313, -199.08634973839895, 180.85605899200485, -60.285352997334954},
      {0.0, -13.563796638614157, 90.62137973668116, -204.04515601697273, 190.48135937835858, -63.493786459452856}};
};

}  // namespace saltation::tableau
