#include "context.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "error.hpp"

namespace qtrace::engine {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr std::uint32_t kMinApi = VK_API_VERSION_1_2;
constexpr std::uint32_t kNeededPushConstants = 128;

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

std::string type_name(vk::PhysicalDeviceType t) {
  switch (t) {
    case vk::PhysicalDeviceType::eDiscreteGpu: return "discrete GPU";
    case vk::PhysicalDeviceType::eIntegratedGpu: return "integrated GPU";
    case vk::PhysicalDeviceType::eVirtualGpu: return "virtual GPU";
    case vk::PhysicalDeviceType::eCpu: return "CPU";
    default: return "other";
  }
}

int type_rank(const std::string& type) {
  static const char* order[] = {"discrete GPU", "integrated GPU", "virtual GPU", "CPU", "other"};
  for (int i = 0; i < 5; ++i)
    if (type == order[i]) return i;
  return 5;
}

std::optional<std::uint32_t> compute_queue_family(const vk::raii::PhysicalDevice& pd) {
  auto families = pd.getQueueFamilyProperties();
  // The first family with compute and timestamps (on the usual drivers the universal family 0, which
  // can also present, so `qtrace view` works with the same queue).
  for (std::uint32_t i = 0; i < families.size(); ++i) {
    const auto& f = families[i];
    if ((f.queueFlags & vk::QueueFlagBits::eCompute) && f.timestampValidBits > 0) return i;
  }
  return std::nullopt;
}

DeviceCandidate evaluate(const vk::raii::PhysicalDevice& pd, int index, const std::vector<std::string>& device_extensions,
                         bool hidden) {
  DeviceCandidate c;
  c.index = index;
  auto props2 = pd.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceDriverProperties>();
  const auto& props = props2.get<vk::PhysicalDeviceProperties2>().properties;
  const auto& driver = props2.get<vk::PhysicalDeviceDriverProperties>();
  c.name = props.deviceName.data();
  c.type = type_name(props.deviceType);
  c.driver = std::string(driver.driverName.data()) + ": " + driver.driverInfo.data();
  c.api_version = props.apiVersion;

  if (hidden) c.rejections.push_back("hidden by QTRACE_HIDE_DEVICES");
  if (props.apiVersion < kMinApi)
    c.rejections.push_back("Vulkan " + version_string(props.apiVersion) + " < 1.2");
  if (!compute_queue_family(pd)) c.rejections.push_back("no compute queue with timestamp support (timestampValidBits = 0)");
  if (props.limits.timestampPeriod <= 0) c.rejections.push_back("timestampPeriod = 0");
  if (props.limits.maxPushConstantsSize < kNeededPushConstants)
    c.rejections.push_back("maxPushConstantsSize = " + std::to_string(props.limits.maxPushConstantsSize) + " < 128");
  auto available = pd.enumerateDeviceExtensionProperties();
  for (const auto& ext : device_extensions) {
    bool found = std::any_of(available.begin(), available.end(),
                             [&](const vk::ExtensionProperties& e) { return ext == e.extensionName.data(); });
    if (!found) c.rejections.push_back("missing extension " + ext);
  }
  return c;
}

vk::raii::Instance create_instance(const vk::raii::Context& loader, bool validation,
                                   const std::vector<std::string>& extra_extensions) {
  vk::ApplicationInfo app("qtrace", VK_MAKE_VERSION(0, 1, 0), "qtrace", VK_MAKE_VERSION(0, 1, 0), kMinApi);
  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  for (const auto& e : extra_extensions) extensions.push_back(e.c_str());
  if (validation) {
    auto available = loader.enumerateInstanceLayerProperties();
    bool found = std::any_of(available.begin(), available.end(),
                             [](const vk::LayerProperties& l) { return std::strcmp(l.layerName, kValidationLayer) == 0; });
    if (!found)
      throw NoDeviceError(std::string("validation requested but ") + kValidationLayer +
                          " is not installed (Debian: vulkan-validationlayers)");
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  vk::InstanceCreateInfo info({}, &app, layers, extensions);
  // Synchronization validation as well as the core checks. Chained on the instance only.
  vk::ValidationFeatureEnableEXT enables[] = {vk::ValidationFeatureEnableEXT::eSynchronizationValidation};
  vk::ValidationFeaturesEXT features(enables, {});
  if (validation) info.pNext = &features;
  try {
    return vk::raii::Instance(loader, info);
  } catch (const vk::SystemError& e) {
    throw NoDeviceError(std::string("no Vulkan driver could be loaded (") + e.what() +
                        "); install a Vulkan driver, e.g. Debian's mesa-vulkan-drivers");
  }
}

std::string describe(const std::vector<DeviceCandidate>& candidates) {
  if (candidates.empty()) return "no Vulkan device found (vkEnumeratePhysicalDevices returned none)";
  std::string s = "no usable Vulkan device:";
  for (const auto& c : candidates) {
    s += "\n  [" + std::to_string(c.index) + "] " + c.name + " (" + c.type + ", " + c.driver + "): ";
    if (c.rejections.empty()) {
      s += "usable";
    } else {
      for (std::size_t i = 0; i < c.rejections.size(); ++i) s += (i ? "; " : "") + c.rejections[i];
    }
  }
  return s;
}

}  // namespace

std::string version_string(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

std::optional<std::size_t> choose_device(const std::vector<DeviceCandidate>& candidates, std::optional<int> wanted) {
  if (wanted) {
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if (candidates[i].index == *wanted && candidates[i].rejections.empty()) return i;
    return std::nullopt;
  }
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!candidates[i].rejections.empty()) continue;
    if (!best || type_rank(candidates[i].type) < type_rank(candidates[*best].type)) best = i;
  }
  return best;
}

std::vector<DeviceCandidate> list_devices() {
  vk::raii::Context loader;
  auto instance = create_instance(loader, false, {});
  vk::raii::PhysicalDevices devices(instance);
  std::vector<DeviceCandidate> out;
  const bool hidden = env_flag("QTRACE_HIDE_DEVICES");
  for (std::size_t i = 0; i < devices.size(); ++i) out.push_back(evaluate(devices[i], static_cast<int>(i), {}, hidden));
  return out;
}

Context::Context(const ContextOptions& options) {
  validation_ = options.validation || env_flag("QTRACE_VALIDATION");
  instance_ = create_instance(loader_, validation_, options.instance_extensions);
  if (validation_) {
    vk::DebugUtilsMessengerCreateInfoEXT info(
        {}, vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
        vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation |
            vk::DebugUtilsMessageTypeFlagBitsEXT::ePerformance,
        &Context::on_validation_message, messages_.get());
    messenger_ = vk::raii::DebugUtilsMessengerEXT(instance_, info);
  }

  // Device selection, with a reason for every rejected device.
  std::optional<int> wanted = options.device_index;
  if (!wanted) {
    if (const char* env = std::getenv("QTRACE_DEVICE"); env && *env) {
      char* end = nullptr;
      long v = std::strtol(env, &end, 10);
      if (*end != '\0' || v < 0) throw NoDeviceError(std::string("QTRACE_DEVICE must be a device index, got '") + env + "'");
      wanted = static_cast<int>(v);
    }
  }
  vk::raii::PhysicalDevices devices(instance_);
  const bool hidden = env_flag("QTRACE_HIDE_DEVICES");
  for (std::size_t i = 0; i < devices.size(); ++i)
    candidates_.push_back(evaluate(devices[i], static_cast<int>(i), options.device_extensions, hidden));
  auto chosen = choose_device(candidates_, wanted);
  if (!chosen) {
    std::string msg = describe(candidates_);
    if (wanted) msg = "device " + std::to_string(*wanted) + " is not usable or does not exist; " + msg;
    throw NoDeviceError(msg);
  }
  physical_ = std::move(devices[*chosen]);
  queue_family_ = *compute_queue_family(physical_);

  // Features: float64 when present (the reference tracer uses it), host query reset (core 1.2).
  auto supported = physical_.getFeatures2<vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan12Features>();
  vk::StructureChain<vk::PhysicalDeviceFeatures2, vk::PhysicalDeviceVulkan12Features> enabled;
  auto& f10 = enabled.get<vk::PhysicalDeviceFeatures2>().features;
  f10.shaderFloat64 = supported.get<vk::PhysicalDeviceFeatures2>().features.shaderFloat64;
  f10.shaderInt64 = supported.get<vk::PhysicalDeviceFeatures2>().features.shaderInt64;
  enabled.get<vk::PhysicalDeviceVulkan12Features>().hostQueryReset =
      supported.get<vk::PhysicalDeviceVulkan12Features>().hostQueryReset;

  float priority = 1.0f;
  vk::DeviceQueueCreateInfo queue_info({}, queue_family_, 1, &priority);
  std::vector<const char*> extensions;
  for (const auto& e : options.device_extensions) extensions.push_back(e.c_str());
  vk::DeviceCreateInfo device_info({}, queue_info, {}, extensions, nullptr);
  device_info.pNext = &enabled.get<vk::PhysicalDeviceFeatures2>();
  device_ = vk::raii::Device(physical_, device_info);
  queue_ = vk::raii::Queue(device_, queue_family_, 0);
  pipeline_cache_ = vk::raii::PipelineCache(device_, vk::PipelineCacheCreateInfo());
  command_pool_ = vk::raii::CommandPool(
      device_, vk::CommandPoolCreateInfo(vk::CommandPoolCreateFlagBits::eResetCommandBuffer, queue_family_));

  const auto& c = candidates_[*chosen];
  const auto props = physical_.getProperties();
  info_.name = c.name;
  info_.driver = c.driver;
  info_.type = c.type;
  info_.api_version = version_string(c.api_version);
  info_.float64 = f10.shaderFloat64 == VK_TRUE;
  info_.timestamp_period_ns = props.limits.timestampPeriod;
  info_.timestamp_valid_bits = physical_.getQueueFamilyProperties()[queue_family_].timestampValidBits;
  info_.max_push_constants = props.limits.maxPushConstantsSize;
  info_.max_texel_buffer_elements = props.limits.maxTexelBufferElements;
}

Context::~Context() {
  if (*device_) device_.waitIdle();
}

void Context::submit_and_wait(const std::function<void(vk::CommandBuffer)>& record) const {
  vk::raii::CommandBuffers buffers(device_, vk::CommandBufferAllocateInfo(*command_pool_, vk::CommandBufferLevel::ePrimary, 1));
  vk::CommandBuffer cb = *buffers[0];
  cb.begin(vk::CommandBufferBeginInfo(vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
  record(cb);
  cb.end();
  vk::raii::Fence fence(device_, vk::FenceCreateInfo());
  vk::SubmitInfo submit({}, {}, cb);
  queue_.submit(submit, *fence);
  check(device_.waitForFences(*fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
}

std::uint32_t Context::memory_type(std::uint32_t type_bits, vk::MemoryPropertyFlags wanted) const {
  auto props = physical_.getMemoryProperties();
  for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i) {
    if ((type_bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & wanted) == wanted) return i;
  }
  throw VulkanError("no memory type with flags " + vk::to_string(wanted), vk::Result::eErrorOutOfDeviceMemory);
}

std::vector<std::string> Context::validation_messages() const {
  std::lock_guard lock(messages_->mutex);
  return messages_->list;
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                               VkDebugUtilsMessageTypeFlagsEXT,
                                                               const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                               void* user) {
  auto* messages = static_cast<Messages*>(user);
  std::string text = std::string(severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "validation error: "
                                                                                           : "validation warning: ") +
                     (data && data->pMessage ? data->pMessage : "");
  std::cerr << text << "\n";
  std::lock_guard lock(messages->mutex);
  messages->list.push_back(std::move(text));
  return VK_FALSE;
}

}  // namespace qtrace::engine
