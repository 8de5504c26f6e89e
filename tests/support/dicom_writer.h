// Writes DICOM slices and TIFF stacks for the loader tests, through GDCM's and libtiff's own
// writers: every attribute the loader reads can be set (or left out, or broken) per slice, so a
// test builds the series it needs at run time from values it knows. Test targets that include
// this link vvrt_gdcm and TIFF::TIFF (tests/CMakeLists.txt).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmImageChangeTransferSyntax.h>
#include <gdcmImageReader.h>
#include <gdcmImageWriter.h>
#include <gdcmJPEGCodec.h>
#include <gdcmJPEGLSCodec.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTag.h>
#include <gdcmTransferSyntax.h>
#include <gdcmVR.h>
#include <gdcmWriter.h>
#include <glm/glm.hpp>
#include <tiffio.h>

namespace vvrt::test {

struct DicomSlice {
  std::string seriesUid = "1.2.826.0.1.3680043.10.1234.1";
  std::string sopInstanceUid;  // empty: derived from the series and the instance number
  std::string description = "test series";
  std::string modality = "CT";
  int rows = 0, columns = 0;
  int bitsAllocated = 16, bitsStored = 16, pixelRepresentation = 0;
  std::vector<std::uint8_t> pixels;  // rows·columns values, little endian
  std::optional<glm::dvec3> position;
  std::optional<std::array<double, 6>> orientation = std::array<double, 6>{1, 0, 0, 0, 1, 0};
  std::optional<glm::dvec2> pixelSpacing = glm::dvec2(1.0);  // x (between columns), y (between rows)
  std::optional<double> slope, intercept, thickness, tilt;
  int instance = 1;
  std::string photometric = "MONOCHROME2";
  int samples = 1;
  std::optional<int> frames;  // Number of Frames; `pixels` then holds every frame, one after another
  // An enhanced multi-frame image: each frame's Image Position (Patient) in the Per-frame
  // Functional Groups, orientation, pixel spacing, thickness and rescale in the Shared ones (not
  // at the top level, as scanners write them).
  std::vector<glm::dvec3> framePositions;
  std::optional<double> spacingBetweenSlices;  // (0018,0088), for a plain multi-frame image
  bool rle = false;  // RLE Lossless (through GDCM's codec) instead of Explicit VR Little Endian
  // Any other transfer syntax GDCM's codecs encode (JPEG, JPEG-LS, JPEG 2000); wins over rle.
  std::optional<gdcm::TransferSyntax::TSType> syntax;
  // Lossy encoding for JPEGBaselineProcess1 / JPEGExtendedProcess2_4 (the JPEG quality, 1-100)
  // and JPEGLSNearLossless (the largest error allowed, NEAR); unset: the codec's default.
  std::optional<int> lossy;
};

inline std::string dicomNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

inline void dicomPut(gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e, gdcm::VR vr, std::string value) {
  if (value.size() % 2 != 0) value += vr == gdcm::VR::UI ? '\0' : ' ';
  gdcm::DataElement de(gdcm::Tag(g, e));
  de.SetVR(vr);
  de.SetByteValue(value.data(), gdcm::VL(static_cast<std::uint32_t>(value.size())));
  ds.Replace(de);
}

inline void dicomPutUS(gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e, int v) {
  const unsigned char b[2] = {static_cast<unsigned char>(v & 0xff), static_cast<unsigned char>((v >> 8) & 0xff)};
  gdcm::DataElement de(gdcm::Tag(g, e));
  de.SetVR(gdcm::VR::US);
  de.SetByteValue(reinterpret_cast<const char*>(b), 2);
  ds.Replace(de);
}

inline void writeDicomSlice(const std::string& path, const DicomSlice& s) {
  gdcm::Writer writer;
  gdcm::File& file = writer.GetFile();
  gdcm::DataSet& ds = file.GetDataSet();
  const bool mr = s.modality == "MR";
  dicomPut(ds, 0x0008, 0x0016, gdcm::VR::UI, mr ? "1.2.840.10008.5.1.4.1.1.4" : "1.2.840.10008.5.1.4.1.1.2");
  dicomPut(ds, 0x0008, 0x0018, gdcm::VR::UI,
           s.sopInstanceUid.empty() ? s.seriesUid + "." + std::to_string(s.instance) : s.sopInstanceUid);
  dicomPut(ds, 0x0008, 0x0060, gdcm::VR::CS, s.modality);
  dicomPut(ds, 0x0008, 0x103e, gdcm::VR::LO, s.description);
  dicomPut(ds, 0x0020, 0x000d, gdcm::VR::UI, "1.2.826.0.1.3680043.10.1234");
  dicomPut(ds, 0x0020, 0x000e, gdcm::VR::UI, s.seriesUid);
  dicomPut(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(s.instance));
  const auto triple = [](const glm::dvec3& p) {
    return dicomNumber(p.x) + "\\" + dicomNumber(p.y) + "\\" + dicomNumber(p.z);
  };
  std::string orientation;
  if (s.orientation) {
    for (int i = 0; i < 6; ++i) {
      if (i > 0) orientation += '\\';
      orientation += dicomNumber((*s.orientation)[std::size_t(i)]);
    }
  }
  if (s.framePositions.empty()) {
    if (s.position) dicomPut(ds, 0x0020, 0x0032, gdcm::VR::DS, triple(*s.position));
    if (s.orientation) dicomPut(ds, 0x0020, 0x0037, gdcm::VR::DS, orientation);
    if (s.pixelSpacing)
      dicomPut(ds, 0x0028, 0x0030, gdcm::VR::DS,
               dicomNumber(s.pixelSpacing->y) + "\\" + dicomNumber(s.pixelSpacing->x));
    if (s.thickness) dicomPut(ds, 0x0018, 0x0050, gdcm::VR::DS, dicomNumber(*s.thickness));
    if (s.slope) dicomPut(ds, 0x0028, 0x1053, gdcm::VR::DS, dicomNumber(*s.slope));
    if (s.intercept) dicomPut(ds, 0x0028, 0x1052, gdcm::VR::DS, dicomNumber(*s.intercept));
  } else {
    // The functional groups: one item holding a macro's sequence of one item.
    const auto macro = [](gdcm::DataSet& group, std::uint16_t g, std::uint16_t e, const gdcm::DataSet& content) {
      gdcm::SmartPointer<gdcm::SequenceOfItems> sq = new gdcm::SequenceOfItems;
      sq->SetLengthToUndefined();
      gdcm::Item item;
      item.SetVLToUndefined();
      item.SetNestedDataSet(content);
      sq->AddItem(item);
      gdcm::DataElement de(gdcm::Tag(g, e));
      de.SetVR(gdcm::VR::SQ);
      de.SetValue(*sq);
      de.SetVLToUndefined();
      group.Replace(de);
    };
    const auto groups = [](gdcm::DataSet& target, std::uint16_t e, const std::vector<gdcm::DataSet>& items) {
      gdcm::SmartPointer<gdcm::SequenceOfItems> sq = new gdcm::SequenceOfItems;
      sq->SetLengthToUndefined();
      for (const gdcm::DataSet& content : items) {
        gdcm::Item item;
        item.SetVLToUndefined();
        item.SetNestedDataSet(content);
        sq->AddItem(item);
      }
      gdcm::DataElement de(gdcm::Tag(0x5200, e));
      de.SetVR(gdcm::VR::SQ);
      de.SetValue(*sq);
      de.SetVLToUndefined();
      target.Replace(de);
    };
    gdcm::DataSet shared;
    if (s.orientation) {
      gdcm::DataSet o;
      dicomPut(o, 0x0020, 0x0037, gdcm::VR::DS, orientation);
      macro(shared, 0x0020, 0x9116, o);
    }
    gdcm::DataSet measures;
    if (s.pixelSpacing)
      dicomPut(measures, 0x0028, 0x0030, gdcm::VR::DS,
               dicomNumber(s.pixelSpacing->y) + "\\" + dicomNumber(s.pixelSpacing->x));
    if (s.thickness) dicomPut(measures, 0x0018, 0x0050, gdcm::VR::DS, dicomNumber(*s.thickness));
    macro(shared, 0x0028, 0x9110, measures);
    if (s.slope || s.intercept) {
      gdcm::DataSet t;
      dicomPut(t, 0x0028, 0x1053, gdcm::VR::DS, dicomNumber(s.slope.value_or(1.0)));
      dicomPut(t, 0x0028, 0x1052, gdcm::VR::DS, dicomNumber(s.intercept.value_or(0.0)));
      macro(shared, 0x0028, 0x9145, t);
    }
    groups(ds, 0x9229, {shared});
    std::vector<gdcm::DataSet> perFrame;
    for (const glm::dvec3& p : s.framePositions) {
      gdcm::DataSet frame, position;
      dicomPut(position, 0x0020, 0x0032, gdcm::VR::DS, triple(p));
      macro(frame, 0x0020, 0x9113, position);
      perFrame.push_back(frame);
    }
    groups(ds, 0x9230, perFrame);
  }
  if (s.spacingBetweenSlices) dicomPut(ds, 0x0018, 0x0088, gdcm::VR::DS, dicomNumber(*s.spacingBetweenSlices));
  if (s.tilt) dicomPut(ds, 0x0018, 0x1120, gdcm::VR::DS, dicomNumber(*s.tilt));
  if (s.frames) dicomPut(ds, 0x0028, 0x0008, gdcm::VR::IS, std::to_string(*s.frames));
  dicomPutUS(ds, 0x0028, 0x0002, s.samples);
  dicomPut(ds, 0x0028, 0x0004, gdcm::VR::CS, s.photometric);
  dicomPutUS(ds, 0x0028, 0x0010, s.rows);
  dicomPutUS(ds, 0x0028, 0x0011, s.columns);
  dicomPutUS(ds, 0x0028, 0x0100, s.bitsAllocated);
  dicomPutUS(ds, 0x0028, 0x0101, s.bitsStored);
  dicomPutUS(ds, 0x0028, 0x0102, s.bitsStored - 1);
  dicomPutUS(ds, 0x0028, 0x0103, s.pixelRepresentation);
  {
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
    pixels.SetVR(s.bitsAllocated == 8 ? gdcm::VR::OB : gdcm::VR::OW);
    std::vector<std::uint8_t> bytes = s.pixels;
    if (bytes.size() % 2 != 0) bytes.push_back(0);
    pixels.SetByteValue(reinterpret_cast<const char*>(bytes.data()),
                        gdcm::VL(static_cast<std::uint32_t>(bytes.size())));
    ds.Replace(pixels);
  }
  file.GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
  writer.SetFileName(path.c_str());
  if (!writer.Write()) throw std::runtime_error("GDCM could not write " + path);
  if (!s.rle && !s.syntax) return;
  // The pixels encoded by GDCM's own codecs (RLE, JPEG, JPEG-LS, JPEG 2000), as a compressing
  // scanner or PACS would write them, and put back into the header written above (GDCM's
  // ImageWriter would rewrite position, spacing and the functional groups by its own rules).
  gdcm::ImageReader reader;
  reader.SetFileName(path.c_str());
  if (!reader.Read()) throw std::runtime_error("GDCM could not read back " + path);
  gdcm::ImageChangeTransferSyntax change;
  const gdcm::TransferSyntax::TSType syntax = s.syntax ? *s.syntax : gdcm::TransferSyntax::RLELossless;
  change.SetTransferSyntax(syntax);
  change.SetInput(reader.GetImage());
  gdcm::JPEGCodec jpeg;
  gdcm::JPEGLSCodec jpegLs;
  if (s.lossy && syntax == gdcm::TransferSyntax::JPEGLSNearLossless) {
    jpegLs.SetLossless(false);
    jpegLs.SetLossyError(*s.lossy);
    change.SetUserCodec(&jpegLs);
  } else if (s.lossy) {
    jpeg.SetLossless(false);
    jpeg.SetQuality(double(*s.lossy));
    change.SetUserCodec(&jpeg);
  }
  if (!change.Change()) throw std::runtime_error("GDCM could not compress " + path);
  gdcm::DataElement encoded = change.GetOutput().GetDataElement();
  encoded.SetTag(gdcm::Tag(0x7fe0, 0x0010));
  encoded.SetVR(gdcm::VR::OB);  // encapsulated pixel data is OB (Part 5 §A.4)
  ds.Replace(encoded);
  gdcm::Writer compressed;
  compressed.GetFile().SetDataSet(ds);
  compressed.GetFile().GetHeader().SetDataSetTransferSyntax(syntax);
  compressed.SetFileName(path.c_str());
  if (!compressed.Write()) throw std::runtime_error("GDCM could not write the compressed " + path);
}

template <class T>
std::vector<std::uint8_t> littleEndianBytes(const std::vector<T>& values) {
  std::vector<std::uint8_t> out(values.size() * sizeof(T));
  std::memcpy(out.data(), values.data(), out.size());
  return out;
}

// One TIFF page per slice (a multi-page file), or one file per slice: `pages` holds each
// slice's values; sampleFormat SAMPLEFORMAT_UINT / INT / IEEEFP; compression COMPRESSION_NONE,
// COMPRESSION_LZW, COMPRESSION_ADOBE_DEFLATE; tile > 0 writes tiles of that size.
template <class T>
void writeTiff(const std::string& path, int width, int height, const std::vector<std::vector<T>>& pages,
               std::uint16_t sampleFormat, std::uint16_t compression = COMPRESSION_NONE, std::uint32_t tile = 0,
               std::uint16_t samplesPerPixel = 1) {
  TIFF* t = TIFFOpen(path.c_str(), "w");
  if (t == nullptr) throw std::runtime_error("libtiff could not create " + path);
  for (std::size_t z = 0; z < pages.size(); ++z) {
    TIFFSetField(t, TIFFTAG_IMAGEWIDTH, std::uint32_t(width));
    TIFFSetField(t, TIFFTAG_IMAGELENGTH, std::uint32_t(height));
    TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, std::uint16_t(8 * sizeof(T)));
    TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, samplesPerPixel);
    TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, sampleFormat);
    TIFFSetField(t, TIFFTAG_PHOTOMETRIC, samplesPerPixel == 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
    TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
    TIFFSetField(t, TIFFTAG_COMPRESSION, compression);
    TIFFSetField(t, TIFFTAG_IMAGEDESCRIPTION, "vvrt test stack");
    if (pages.size() > 1) {
      TIFFSetField(t, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
      TIFFSetField(t, TIFFTAG_PAGENUMBER, std::uint16_t(z), std::uint16_t(pages.size()));
    }
    const std::size_t spp = samplesPerPixel;
    std::vector<T> pixels = pages[z];
    if (spp > 1) {
      std::vector<T> wide(pixels.size() * spp);
      for (std::size_t i = 0; i < pixels.size(); ++i)
        for (std::size_t c = 0; c < spp; ++c) wide[i * spp + c] = pixels[i];
      pixels = wide;
    }
    if (tile > 0) {
      TIFFSetField(t, TIFFTAG_TILEWIDTH, tile);
      TIFFSetField(t, TIFFTAG_TILELENGTH, tile);
      std::vector<T> buffer(std::size_t(tile) * tile * spp);
      for (std::uint32_t y0 = 0; y0 < std::uint32_t(height); y0 += tile) {
        for (std::uint32_t x0 = 0; x0 < std::uint32_t(width); x0 += tile) {
          std::fill(buffer.begin(), buffer.end(), T{});
          for (std::uint32_t y = y0; y < std::min<std::uint32_t>(height, y0 + tile); ++y)
            for (std::uint32_t x = x0; x < std::min<std::uint32_t>(width, x0 + tile); ++x)
              for (std::size_t c = 0; c < spp; ++c)
                buffer[((y - y0) * tile + (x - x0)) * spp + c] = pixels[(std::size_t(y) * width + x) * spp + c];
          if (TIFFWriteTile(t, buffer.data(), x0, y0, 0, 0) < 0) throw std::runtime_error("TIFFWriteTile failed");
        }
      }
    } else {
      TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, std::uint32_t(2));
      for (int y = 0; y < height; ++y) {
        if (TIFFWriteScanline(t, pixels.data() + std::size_t(y) * width * spp, std::uint32_t(y), 0) < 0)
          throw std::runtime_error("TIFFWriteScanline failed");
      }
    }
    if (!TIFFWriteDirectory(t)) throw std::runtime_error("TIFFWriteDirectory failed");
  }
  TIFFClose(t);
}

}  // namespace vvrt::test
