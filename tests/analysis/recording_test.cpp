#include "analysis/recording.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "support/temp_files.hpp"

namespace forcelink::analysis {
namespace {

std::string write(const std::string& body) {
  static int n = 0;
  const std::string p = testing::temp_file("rec_" + std::to_string(n++) + ".csv");
  std::ofstream(p) << body;
  return p;
}

std::string good_row(double t) {
  std::string r = std::to_string(t);
  for (int i = 1; i < kTrialCsvColumns; ++i) r += ",0";
  return r + "\n";
}

TEST(Recording, ReadsTheEnergiesAndTheContactDetailAndStillReadsRecordingsMadeBeforeThem) {
  std::string row = "0.5";
  for (int i = 1; i < kColumnContactObstacle; ++i) row += ",0";
  const auto rec = read_recording(
      write(std::string(kTrialCsvHeader) + "\n" + row + ",2,0.3,0.04,0.1,1.5,1.25,0.75,2,-12.5,850.5,4000\n"));
  ASSERT_EQ(rec.rows.size(), 1u);
  EXPECT_EQ(rec.rows[0].phase_lock, 2);
  EXPECT_EQ(rec.rows[0].phase_error_us, -12.5);
  EXPECT_EQ(rec.rows[0].device_age_us, 850.5);
  EXPECT_EQ(rec.rows[0].feedback_hold_us, 4000.0);
  // 40 columns under the header before the deadband (protocol 1.7): the device's age, no hold.
  const auto rec16 = read_recording(
      write(std::string(kTrialCsvHeaderBefore17) + "\n" + row + ",2,0.3,0.04,0.1,1.5,1.25,0.75,2,-12.5,850.5\n"));
  ASSERT_EQ(rec16.rows.size(), 1u);
  EXPECT_EQ(rec16.rows[0].device_age_us, 850.5);
  EXPECT_EQ(rec16.rows[0].feedback_hold_us, 0.0);
  // 39 columns under the header before the device's measurement age: the phase lock, no age.
  const auto rec15 = read_recording(
      write(std::string(kTrialCsvHeaderBefore16) + "\n" + row + ",2,0.3,0.04,0.1,1.5,1.25,0.75,2,-12.5\n"));
  ASSERT_EQ(rec15.rows.size(), 1u);
  EXPECT_EQ(rec15.rows[0].phase_error_us, -12.5);
  EXPECT_EQ(rec15.rows[0].device_age_us, -1.0);
  // 37 columns under the header of protocol 1.4: the energies, no phase lock.
  const auto rec14 = read_recording(
      write(std::string(kTrialCsvHeaderBefore15) + "\n" + row + ",2,0.3,0.04,0.1,1.5,1.25,0.75\n"));
  ASSERT_EQ(rec14.rows.size(), 1u);
  EXPECT_EQ(rec14.rows[0].energy_out_j, 1.25);
  EXPECT_EQ(rec14.rows[0].phase_lock, 0);
  // A lock state that is none of the three is not a forcelink row.
  EXPECT_THROW(read_recording(write(std::string(kTrialCsvHeader) + "\n" + row +
                                    ",2,0.3,0.04,0.1,1.5,1.25,0.75,3,0,0,0\n")),
               DataError);
  EXPECT_EQ(rec.rows[0].contact_obstacle, 2);
  EXPECT_EQ(rec.rows[0].contact_point_m, (std::array<double, 3>{0.3, 0.04, 0.1}));
  EXPECT_EQ(rec.rows[0].energy_in_j, 1.5);
  EXPECT_EQ(rec.rows[0].energy_out_j, 1.25);
  EXPECT_EQ(rec.rows[0].passivity_alpha, 0.75);
  // 34 columns under the header of protocol 1.3: the contact detail, no energies.
  const auto rec13 =
      read_recording(write(std::string(kTrialCsvHeaderBefore14) + "\n" + row + ",2,0.3,0.04,0.1\n"));
  ASSERT_EQ(rec13.rows.size(), 1u);
  EXPECT_EQ(rec13.rows[0].contact_obstacle, 2);
  EXPECT_EQ(rec13.rows[0].energy_out_j, 0.0);
  // 30 columns under the header of the time: no detail, nothing else lost.
  const auto old = read_recording(write(std::string(kTrialCsvHeaderBefore13) + "\n" + row + "\n"));
  ASSERT_EQ(old.rows.size(), 1u);
  EXPECT_EQ(old.rows[0].contact_obstacle, -1);
  EXPECT_DOUBLE_EQ(old.rows[0].t_s, 0.5);
  // A contact obstacle that is no index is not a forcelink row.
  EXPECT_THROW(read_recording(write(std::string(kTrialCsvHeader) + "\n" + row + ",2.5,0,0,0,0,0,0,0,0,0\n")),
               DataError);
}

TEST(Recording, ReadsEveryRow) {
  const auto rec = read_recording(write(std::string(kTrialCsvHeader) + "\n" + good_row(0) + good_row(0.001)));
  EXPECT_EQ(rec.rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rec.rows[1].t_s, 0.001);
  EXPECT_FALSE(rec.facts.truncated_last_row);
}

TEST(Recording, ToleratesAndReportsACutLastRow) {
  const auto rec = read_recording(write(std::string(kTrialCsvHeader) + "\n" + good_row(0) + "0.001,0.5,1e"));
  EXPECT_EQ(rec.rows.size(), 1u);
  EXPECT_TRUE(rec.facts.truncated_last_row);
}

TEST(Recording, ABadRowInTheMiddleIsAnErrorNamingItsLine) {
  try {
    read_recording(
        write(std::string(kTrialCsvHeader) + "\n" + good_row(0) + "0.001,zzz\n" + good_row(0.002)));
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: malformed row"), std::string::npos) << e.what();
  }
}

TEST(Recording, RefusesAFileThatIsNotARecording) {
  EXPECT_THROW(read_recording(write("time,x\n1,2\n")), DataError);
}

TEST(Recording, TheEndLineSaysHowTheTrialEndedAndOtherCommentsAreSkipped) {
  const std::string body = std::string(kTrialCsvHeader) + "\n# a note of the experimenter's\n" + good_row(0) +
                           good_row(0.001) + std::string(kEndedByPrefix) + "link lost: slave said bye\n";
  const auto rec = read_recording(write(body));
  EXPECT_EQ(rec.rows.size(), 2u);
  EXPECT_EQ(rec.facts.ended_by, "link lost: slave said bye");
  EXPECT_EQ(read_recording(write(std::string(kTrialCsvHeader) + "\n" + good_row(0))).facts.ended_by, "");
}

TEST(Recording, ALineLongerThanAnyRowIsRefusedNamingItsLineWithoutReadingItWhole) {
  try {
    read_recording(
        write(std::string(kTrialCsvHeader) + "\n" + good_row(0) + std::string(100'000, '7') + "\n"));
    FAIL() << "accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: line longer than 4096 characters"), std::string::npos)
        << e.what();
  }
}

TEST(Recording, RefusesAFlagOrEngagementOutsideItsValues) {
  // Found by fuzz_recording: an engagement of 10000 was cast to a byte (tests/fuzz/corpus/recording/).
  std::string row = "0";
  for (int i = 1; i < kTrialCsvColumns; ++i) row += (i == kColumnEngagement) ? ",10000" : ",0";
  EXPECT_THROW(read_recording(write(std::string(kTrialCsvHeader) + "\n" + row + "\n" + good_row(1))),
               DataError);
  std::string contact = "0";
  for (int i = 1; i < kTrialCsvColumns; ++i) contact += (i == kColumnContact) ? ",0.5" : ",0";
  EXPECT_THROW(read_recording(write(std::string(kTrialCsvHeader) + "\n" + contact + "\n" + good_row(1))),
               DataError);
}

TEST(Recording, AnEmptyFileOrAHeaderWithoutRowsIsAnError) {
  EXPECT_THROW(read_recording(write("")), DataError);
  EXPECT_THROW(read_recording(write(std::string(kTrialCsvHeader) + "\n")), DataError);
}

TEST(Recording, AcceptsCrlfLineEndings) {
  auto crlf_row = [](double t) {
    std::string r = good_row(t);
    r.pop_back();
    return r + "\r\n";
  };
  const std::string crlf = std::string(kTrialCsvHeader) + "\r\n" + crlf_row(0) + crlf_row(0.001);
  const auto rec = read_recording(write(crlf));
  EXPECT_EQ(rec.rows.size(), 2u);
}

TEST(Recording, TimeThatRepeatsOrGoesBackIsRefusedNamingTheLine) {
  for (const double t : {0.001, 0.0005}) {
    try {
      read_recording(write(std::string(kTrialCsvHeader) + "\n" + good_row(0) + good_row(0.001) +
                           good_row(t == 0.001 ? 0.001 : 0.0005)));
      FAIL() << "no error for t = " << t;
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find(":4: time t_s"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace forcelink::analysis
