#include "factory_drivers/transport.h"

#include <cstdio>
#include <libusb.h>

namespace factory_drivers
{
namespace nxt
{
struct UsbTransport::Impl
{
  libusb_context* context = nullptr;
  libusb_device_handle* handle = nullptr;
  bool claimed = false;
};

namespace
{
std::string usbError(int code)
{
  return std::string(libusb_error_name(code)) + " (" + libusb_strerror(static_cast<libusb_error>(code)) + ")";
}
}  // namespace

UsbTransport::UsbTransport(UsbSettings settings) : settings_(settings), impl_(new Impl) {}

UsbTransport::~UsbTransport()
{
  close();
  if (impl_->context)
    libusb_exit(impl_->context);
}

std::string UsbTransport::describe() const
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "usb %04x:%04x #%d", settings_.vendor_id, settings_.product_id, settings_.index);
  return buf;
}

bool UsbTransport::isOpen() const
{
  return impl_->handle != nullptr && impl_->claimed;
}

void UsbTransport::open()
{
  close();
  if (!impl_->context)
  {
    const int r = libusb_init(&impl_->context);
    if (r != 0)
    {
      impl_->context = nullptr;
      throw TransportError(TransportError::Kind::IO, "libusb_init failed: " + usbError(r));
    }
  }
  libusb_device** list = nullptr;
  const ssize_t count = libusb_get_device_list(impl_->context, &list);
  if (count < 0)
    throw TransportError(TransportError::Kind::IO, "cannot list USB devices: " + usbError(static_cast<int>(count)));
  libusb_device* found = nullptr;
  int seen = 0;
  for (ssize_t i = 0; i < count; ++i)
  {
    libusb_device_descriptor desc;
    if (libusb_get_device_descriptor(list[i], &desc) != 0)
      continue;
    if (desc.idVendor == settings_.vendor_id && desc.idProduct == settings_.product_id)
    {
      if (seen++ == settings_.index)
      {
        found = libusb_ref_device(list[i]);
        break;
      }
    }
  }
  libusb_free_device_list(list, 1);
  if (!found)
    throw TransportError(TransportError::Kind::NOT_FOUND,
                         "no NXT on USB (" + describe() + ", " + std::to_string(seen) +
                             " matching devices found); plug it in and switch it on, or use the Bluetooth device");
  const int r = libusb_open(found, &impl_->handle);
  libusb_unref_device(found);
  if (r != 0)
  {
    impl_->handle = nullptr;
    throw TransportError(r == LIBUSB_ERROR_ACCESS ? TransportError::Kind::PERMISSION : TransportError::Kind::IO,
                         "cannot open " + describe() + ": " + usbError(r) +
                             (r == LIBUSB_ERROR_ACCESS ? "; add a udev rule giving your user access to 0694:0002"
                                                       : ""));
  }
  libusb_set_auto_detach_kernel_driver(impl_->handle, 1);
  const int c = libusb_claim_interface(impl_->handle, settings_.interface);
  if (c != 0)
  {
    libusb_close(impl_->handle);
    impl_->handle = nullptr;
    throw TransportError(TransportError::Kind::IO, "cannot claim interface " + std::to_string(settings_.interface) +
                                                       " of " + describe() + ": " + usbError(c) +
                                                       " (another program using the brick?)");
  }
  impl_->claimed = true;
}

void UsbTransport::close()
{
  if (impl_->handle)
  {
    if (impl_->claimed)
      libusb_release_interface(impl_->handle, settings_.interface);
    libusb_close(impl_->handle);
  }
  impl_->handle = nullptr;
  impl_->claimed = false;
}

void UsbTransport::send(const Bytes& telegram)
{
  if (!isOpen())
    throw TransportError(TransportError::Kind::CLOSED, describe() + " is not open");
  if (telegram.empty() || telegram.size() > MAX_TELEGRAM_SIZE)
    throw std::invalid_argument("NXT telegram of " + std::to_string(telegram.size()) + " bytes cannot be sent");
  int sent = 0;
  Bytes copy = telegram;
  const int r = libusb_bulk_transfer(impl_->handle, settings_.endpoint_out, copy.data(), static_cast<int>(copy.size()),
                                     &sent, 1000);
  if (r == LIBUSB_ERROR_NO_DEVICE || r == LIBUSB_ERROR_PIPE || r == LIBUSB_ERROR_IO)
  {
    close();
    throw TransportError(TransportError::Kind::CLOSED, describe() + " lost while writing: " + usbError(r));
  }
  if (r != 0 || sent != static_cast<int>(copy.size()))
    throw TransportError(TransportError::Kind::TIMEOUT, describe() + ": bulk write failed: " + usbError(r));
}

Bytes UsbTransport::receive(double timeout_s)
{
  if (!isOpen())
    throw TransportError(TransportError::Kind::CLOSED, describe() + " is not open");
  Bytes buf(MAX_TELEGRAM_SIZE);
  int got = 0;
  const unsigned timeout_ms = static_cast<unsigned>(timeout_s * 1000.0) + 1;
  const int r = libusb_bulk_transfer(impl_->handle, settings_.endpoint_in, buf.data(), static_cast<int>(buf.size()),
                                     &got, timeout_ms);
  if (r == LIBUSB_ERROR_TIMEOUT)
    throw TransportError(TransportError::Kind::TIMEOUT, "no reply from NXT on " + describe() + " in time");
  if (r != 0)
  {
    close();
    throw TransportError(TransportError::Kind::CLOSED, describe() + " lost while reading: " + usbError(r));
  }
  buf.resize(static_cast<size_t>(got));
  return buf;
}

void UsbTransport::flushInput()
{
  if (!isOpen())
    return;
  Bytes buf(MAX_TELEGRAM_SIZE);
  int got = 0;
  for (int i = 0; i < 4; ++i)
    if (libusb_bulk_transfer(impl_->handle, settings_.endpoint_in, buf.data(), static_cast<int>(buf.size()), &got, 5) !=
        0)
      break;
}

}  // namespace nxt
}  // namespace factory_drivers
