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
  /// A hardware-calibrated converter's untrimmed offset [V] (what its channels put out, or read, beyond the
  /// nominal), trimmed by caldac channel `trim_caldac` (−1: none) by trim_v_per_step for each step above
  /// the caldacs' power-up middle (kCaldacMiddle).
  double offset_v = 0.0;
  int trim_caldac = -1;
  double trim_v_per_step = 0.0;
};

/// The caldacs' value at power-up, before a calibration file sets them: mid-scale of an 8-bit DAC.
inline constexpr unsigned kCaldacMiddle = 128;

struct BoardProfile {
  std::string driver = "forcelink_sim", board = "sim16";
  Converter inputs, outputs;
  bool attached = true;  ///< false: a /dev/comediN no driver is attached to (every ioctl: ENODEV)
  int digital_lines = 8;
  bool dio_8255 = false;  ///< an 8255's DIO: configuring a line sets its port's direction (A, B, C low/high)
  int calibration_subdevice = -1;  ///< the caldacs' subdevice (COMEDI_SUBD_CALIB), −1: none
  int caldacs = 0;                 ///< its channels (8-bit each here)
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
/// range 0 is ±5 V (then ±10 V, 0–5 V, 0–10 V). Calibrated in hardware (caldacs and trim pots). Its digital
/// I/O (subdevice 2) is an 8255 (subdev_8255_init): 24 lines, ports A (0–7) and B (8–15) configured whole,
/// port C in halves (16–19, 20–23) — comedi_8255.c's insn_config masks.
inline BoardProfile cb_pcidas1602_16() {
  BoardProfile p{
      "cb_pcidas",
      "pci-das1602/16",
      {65535, {{-10, 10}, {-5, 5}, {-2.5, 2.5}, {-1.25, 1.25}, {0, 10}, {0, 5}, {0, 2.5}, {0, 1.25}}, false},
      {65535, {{-5, 5}, {-10, 10}, {0, 5}, {0, 10}}, false}};
  p.digital_lines = 24;
  p.dio_8255 = true;
  return p;
}

/// ni_pcimio, "pci-6052e" (an E-series board, calibrated in hardware): 16-bit converters; ai_gain_16 in
/// (range_ni_E_ai: ±10 … ±0.05 V, then 0–20 … 0–0.1 V) and range_ni_E_ao_ext out (±10 V, 0–10 V, external
/// ±1 and 0–1); caldacs {ad8804, ad8804, ad8522} on subdevice 5 (ni_mio_common's NI_CALIBRATION_SUBDEV),
/// 12 + 12 + 2 channels — here all 8-bit (the ad8522's two are 12-bit on the board). The untrimmed offsets
/// (+12 mV out, −8 mV in) and which caldac trims them are the simulation's, not NI's.
inline BoardProfile ni_pci6052e() {
  BoardProfile p{"ni_pcimio",
                 "pci-6052e",
                 {65535,
                  {{-10, 10},
                   {-5, 5},
                   {-2.5, 2.5},
                   {-1, 1},
                   {-0.5, 0.5},
                   {-0.25, 0.25},
                   {-0.1, 0.1},
                   {-0.05, 0.05},
                   {0, 20},
                   {0, 10},
                   {0, 5},
                   {0, 2},
                   {0, 1},
                   {0, 0.5},
                   {0, 0.2},
                   {0, 0.1}},
                  false},
                 {65535, {{-10, 10}, {0, 10}, {-1, 1, true}, {0, 1, true}}, false}};
  p.inputs.offset_v = -0.008, p.inputs.trim_caldac = 1, p.inputs.trim_v_per_step = 0.001;
  p.outputs.offset_v = 0.012, p.outputs.trim_caldac = 4, p.outputs.trim_v_per_step = 0.001;
  p.calibration_subdevice = 5;
  p.caldacs = 26;
  return p;
}

/// A /dev/comediN node with no driver attached (a legacy minor made by comedi_num_legacy_minors, or a board
/// whose driver did not configure it): the kernel answers every ioctl but COMEDI_DEVCONFIG with ENODEV, and
/// refuses the open itself without CAP_SYS_ADMIN (comedi_fops.c).
inline BoardProfile unattached() {
  // No driver, so no names or converters to report (spelled out: GCC 12 flags the defaults' copy here).
  BoardProfile p{"", "", {65535, {{-10, 10}}, false}, {65535, {{-10, 10}}, false}};
  p.attached = false;
  return p;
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
