// The Open browser's lines about a file before it loads (ui/model/volume_facts.h), from the
// header facts inspectVolume reads; a DICOM series written here with GDCM's writer.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "vvrt/raycast/volume_io.h"
#include "vvrt/tests/support/dicom_writer.h"
#include "vvrt/tests/support/test_volumes.h"
#include "vvrt/ui/model/volume_facts.h"

namespace vvrt::ui {
namespace {

TEST(VolumeFacts, ADicomSeriesSaysDimsTypeSpacingOrientationAndDescription) {
  test::ScratchDir dir;
  for (int z = 0; z < 3; ++z) {
    test::DicomSlice s;
    s.rows = 4;
    s.columns = 5;
    s.bitsStored = 12;
    s.slope = 1;
    s.intercept = -1024;
    s.description = "head";
    s.pixels = std::vector<std::uint8_t>(40, 1);
    s.position = glm::dvec3(0, 0, 3.0 * z);
    s.pixelSpacing = glm::dvec2(0.5, 0.5);
    s.instance = z + 1;
    std::string name = std::to_string(z);  // (not "s" + ...: GCC 12 warns falsely, -Wrestrict)
    name += ".dcm";
    test::writeDicomSlice(dir.file(name), s);
  }
  const std::vector<std::string> lines = volumeFacts(inspectVolume(dir.path().string()));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "DICOM: CT \"head\"");
  EXPECT_EQ(lines[1], "5 x 4 x 3 voxels, uint16, 12 bits stored, rescaled 1*v - 1024 (loads as int16)");
  EXPECT_EQ(lines[2], "spacing 0.5 x 0.5 x 3");
  EXPECT_EQ(lines[3], "axes point L, P, S (RAS, from dicom)");
}

TEST(VolumeFacts, SeveralSeriesOnlyCountedAndEachOnALine) {
  VolumeFileInfo info;
  info.format = "DICOM";
  info.series = {{"1.2", "abdomen", "CT", 240, {512, 512}}, {"1.3", "", "CT", 1, {512, 512}}};
  EXPECT_EQ(volumeFacts(info), std::vector<std::string>{"DICOM, 2 series in the folder; pick one below"});
  EXPECT_EQ(seriesLine(info.series[0]), "CT \"abdomen\", 240 slices of 512x512");
  EXPECT_EQ(seriesLine(info.series[1]), "CT, 1 slice of 512x512");
}

TEST(VolumeFacts, DirectionsAndFourD) {
  EXPECT_EQ(rasDirection({1, 0, 0}), "R");
  EXPECT_EQ(rasDirection({0, -1, 0}), "P");
  EXPECT_EQ(rasDirection({0, 0.1f, -0.995f}), "I");
  EXPECT_EQ(rasDirection({0.7071f, 0.7071f, 0}), "oblique");
  VolumeFileInfo info;
  info.format = "NIfTI";
  info.dims = {64, 64, 30};
  info.type = "int16";
  info.frames = 120;
  const auto lines = volumeFacts(info);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[3], "no orientation in the file");
  EXPECT_EQ(lines[4], "120 volumes (4-D): the Frame slider steps through them");
}

}  // namespace
}  // namespace vvrt::ui
