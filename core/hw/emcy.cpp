#include "core/hw/emcy.h"

#include <cstdio>

#include "core/hw/cob_id.h"

namespace exo::hw {
namespace {

struct CodeText {
  uint16_t code;
  std::string_view text;
};

// specific codes of CiA 301 (communication) and CiA 402 (drives)
constexpr CodeText kCodes[] = {
    {0x0000, "Error reset or no error"},
    {0x1000, "Generic error"},
    {0x2310, "Continuous over-current"},
    {0x2320, "Short circuit at outputs"},
    {0x2330, "Load dump at outputs"},
    {0x3210, "DC link over-voltage"},
    {0x3220, "DC link under-voltage"},
    {0x4210, "Excess temperature device"},
    {0x4310, "Excess temperature drive"},
    {0x5530, "Data storage (EEPROM) error"},
    {0x6010, "Software reset (watchdog)"},
    {0x7121, "Motor blocked"},
    {0x7300, "Sensor error"},
    {0x7305, "Incremental sensor 1 fault"},
    {0x7310, "Speed sensor error"},
    {0x7320, "Position sensor error"},
    {0x8110, "CAN overrun (objects lost)"},
    {0x8120, "CAN in error passive mode"},
    {0x8130, "Life guard error or heartbeat error"},
    {0x8140, "Recovered from bus off"},
    {0x8150, "CAN-ID collision"},
    {0x8210, "PDO not processed due to length error"},
    {0x8220, "PDO length exceeded"},
    {0x8240, "Unexpected SYNC data length"},
    {0x8250, "RPDO timeout"},
    {0x8400, "Velocity speed controller deviation"},
    {0x8611, "Following error (position control)"},
    {0x8612, "Reference limit"},
    {0xFF00, "Device specific"},
};

}  // namespace

CanFrame EncodeEmcy(uint8_t node, uint16_t error_code, uint8_t error_register,
                    const std::array<uint8_t, 5>& manufacturer) {
  CanFrame f;
  f.id = EmcyCobId(node);
  f.len = 8;
  PutU16(&f.data[0], error_code);
  f.data[2] = error_register;
  for (int i = 0; i < 5; ++i) {
    f.data[3 + i] = manufacturer[i];
  }
  return f;
}

std::optional<EmcyMessage> DecodeEmcy(const CanFrame& f) {
  const CobInfo cob = DecodeCobId(f.id);
  if (cob.function != CobFunction::kEmcy || f.len < 3 || f.rtr) {
    return std::nullopt;
  }
  EmcyMessage m;
  m.node = cob.node;
  m.error_code = GetU16(&f.data[0]);
  m.error_register = f.data[2];
  for (int i = 0; i < 5 && 3 + i < f.len; ++i) {
    m.manufacturer[i] = f.data[3 + i];
  }
  return m;
}

std::string_view EmcyCodeClass(uint16_t code) {
  switch (code >> 8) {
    case 0x00:
      return "Error reset or no error";
    case 0x10:
      return "Generic error";
    case 0x20:
      return "Current";
    case 0x21:
      return "Current, device input side";
    case 0x22:
      return "Current inside the device";
    case 0x23:
      return "Current, device output side";
    case 0x30:
      return "Voltage";
    case 0x31:
      return "Mains voltage";
    case 0x32:
      return "Voltage inside the device";
    case 0x33:
      return "Output voltage";
    case 0x40:
      return "Temperature";
    case 0x41:
      return "Ambient temperature";
    case 0x42:
      return "Device temperature";
    case 0x43:
      return "Drive temperature";
    case 0x50:
      return "Device hardware";
    case 0x60:
      return "Device software";
    case 0x61:
      return "Internal software";
    case 0x62:
      return "User software";
    case 0x63:
      return "Data set";
    case 0x70:
      return "Additional modules";
    case 0x71:
      return "Motor";
    case 0x73:
      return "Sensor";
    case 0x80:
      return "Monitoring";
    case 0x81:
      return "Communication";
    case 0x82:
      return "Protocol error";
    case 0x84:
      return "Velocity speed controller";
    case 0x86:
      return "Position controller";
    case 0x90:
      return "External error";
    case 0xF0:
      return "Additional functions";
    case 0xFF:
      return "Device specific";
    default:
      break;
  }
  switch (code >> 12) {
    case 0x2:
      return "Current";
    case 0x3:
      return "Voltage";
    case 0x4:
      return "Temperature";
    case 0x5:
      return "Device hardware";
    case 0x6:
      return "Device software";
    case 0x7:
      return "Additional modules";
    case 0x8:
      return "Monitoring";
    case 0x9:
      return "External error";
    default:
      return "Unknown error class";
  }
}

std::string_view EmcyCodeText(uint16_t code) {
  for (const CodeText& c : kCodes) {
    if (c.code == code) {
      return c.text;
    }
  }
  return EmcyCodeClass(code);
}

std::string ErrorRegisterText(uint8_t reg) {
  constexpr std::string_view kBits[8] = {"generic",     "current",       "voltage",
                                         "temperature", "communication", "device profile",
                                         "reserved",    "manufacturer"};
  std::string out;
  for (int b = 0; b < 8; ++b) {
    if ((reg >> b) & 1) {
      if (!out.empty()) {
        out += ", ";
      }
      out += kBits[b];
    }
  }
  return out.empty() ? "none" : out;
}

std::string DescribeEmcy(const EmcyMessage& m) {
  char head[48];
  std::snprintf(head, sizeof head, "node %u EMCY 0x%04X ", unsigned{m.node},
                unsigned{m.error_code});
  return head + std::string(EmcyCodeText(m.error_code)) +
         " (register: " + ErrorRegisterText(m.error_register) + ")";
}

}  // namespace exo::hw
