#pragma once
// The boards a simulated board can pretend to be: the driver's and board's names, and each analog
// subdevice's converter (steps, ranges, software calibration), as the kernel's comedi driver tables give them
// (drivers/comedi/drivers/<driver>.c), so that the DAQ layer meets the ranges real boards offer.
#include <string>
#include <vector>

namespace forcelink::comedi_sim {

/// One entry of a driver's range table: [min_v, max_v], or that times the external reference.
struct BoardRange {
  double min_v = -10, max_v = 10;
  bool external = false;  ///< RF_EXTERNAL: a fraction of a reference voltage wired to the board
};

struct Converter {
  unsigned maxdata = 65535;
  std::vector<BoardRange> ranges{{-10, 10}};
  bool soft_calibrated = false;  ///< SDF_SOFT_CALIBRATED: the conversion is in a calibration file
};

struct BoardProfile {
  std::string driver = "forcelink_sim", board = "sim16";
  Converter inputs, outputs;
};

/// The simulation's own board: 16 bits on ±10 V, one range each way.
inline BoardProfile sim16() {
  return {};
}

/// ni_pcimio, "pci-6251" (an M-series board): 16-bit converters; range_ni_M_625x_ao (±10 V, ±5 V, external
/// ±1) and the 625x inputs' seven bipolar ranges; M-series subdevices are soft-calibrated (ni_mio_common:
/// comedi_soft_calibrate writes their polynomials to a calibration file).
inline BoardProfile ni_pci6251() {
  return {"ni_pcimio",
          "pci-6251",
          {65535, {{-10, 10}, {-5, 5}, {-2, 2}, {-1, 1}, {-0.5, 0.5}, {-0.2, 0.2}, {-0.1, 0.1}}, true},
          {65535, {{-10, 10}, {-5, 5}, {-1, 1, true}}, true}};
}

/// cb_pcidas, "pci-das1602/16": 16-bit converters; cb_pcidas_ranges in, cb_pcidas_ao_ranges out — whose
/// range 0 is ±5 V (then ±10 V, 0–5 V, 0–10 V). Calibrated in hardware (caldacs and trim pots).
inline BoardProfile cb_pcidas1602_16() {
  return {
      "cb_pcidas",
      "pci-das1602/16",
      {65535, {{-10, 10}, {-5, 5}, {-2.5, 2.5}, {-1.25, 1.25}, {0, 10}, {0, 5}, {0, 2.5}, {0, 1.25}}, false},
      {65535, {{-5, 5}, {-10, 10}, {0, 5}, {0, 10}}, false}};
}

/// adv_pci1710, "pci1710": 12-bit converters; pci1710_ai_range in, and out pci171x_ao_range — unipolar only
/// (0–5 V, 0–10 V from the internal reference, or 0–1 × an external one).
inline BoardProfile adv_pci1710() {
  return {"adv_pci1710",
          "pci1710",
          {4095,
           {{-5, 5},
            {-2.5, 2.5},
            {-1.25, 1.25},
            {-0.625, 0.625},
            {-10, 10},
            {0, 10},
            {0, 5},
            {0, 2.5},
            {0, 1.25}},
           false},
          {4095, {{0, 5}, {0, 10}, {0, 1, true}}, false}};
}

}  // namespace forcelink::comedi_sim
