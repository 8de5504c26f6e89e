// Input (spec 11): action sets and actions, suggested bindings checked against the OpenXR 1.0
// interaction profiles, attachment, xrSyncActions sampling the script, action states, action
// spaces' poses, haptics, and the current interaction profile.
//
// The scripted controllers are the device of the script's "interaction_profile". At the first
// xrSyncActions after attachment that profile becomes current when the application suggested
// bindings for it (XR_TYPE_EVENT_DATA_INTERACTION_PROFILE_CHANGED is queued); an action then
// reads every scripted input its suggested bindings for that profile name. Without bindings for
// that profile nothing is bound (a real runtime might remap; this one stays predictable).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "vvrt/tests/xr_runtime/runtime.h"

namespace vvrt::xrrt {
namespace {

// ---- the interaction profiles of OpenXR 1.0 (spec 6.4) -------------------------------------

enum class Kind { Boolean, Scalar, Axis, Pose, Haptic };

struct Component {
  std::string path;  // after the user path: "input/trigger/value"
  Kind kind;
  std::vector<std::string> userPaths;  // the user paths that have it
};

struct Profile {
  std::string path;
  std::string localizedName;
  std::vector<std::string> userPaths;
  std::vector<Component> components;
};

const std::string kLeft = "/user/hand/left";
const std::string kRight = "/user/hand/right";
const std::string kHead = "/user/head";
const std::string kGamepad = "/user/gamepad";

std::vector<Profile> buildProfiles() {
  const std::vector<std::string> hands{kLeft, kRight};
  auto add = [](Profile& p, const std::vector<std::string>& users,
                std::initializer_list<std::pair<const char*, Kind>> list) {
    for (const auto& [path, kind] : list) p.components.push_back({path, kind, users});
  };
  const auto B = Kind::Boolean, S = Kind::Scalar, A = Kind::Axis, P = Kind::Pose, H = Kind::Haptic;
  std::vector<Profile> profiles;

  Profile simple{"/interaction_profiles/khr/simple_controller", "Simple Controller", hands, {}};
  add(simple, hands,
      {{"input/select/click", B},
       {"input/menu/click", B},
       {"input/grip/pose", P},
       {"input/aim/pose", P},
       {"output/haptic", H}});
  profiles.push_back(simple);

  Profile daydream{"/interaction_profiles/google/daydream_controller", "Daydream Controller", hands, {}};
  add(daydream, hands,
      {{"input/select/click", B},
       {"input/trackpad/x", A},
       {"input/trackpad/y", A},
       {"input/trackpad/click", B},
       {"input/trackpad/touch", B},
       {"input/grip/pose", P},
       {"input/aim/pose", P}});
  profiles.push_back(daydream);

  Profile vive{"/interaction_profiles/htc/vive_controller", "Vive Controller", hands, {}};
  add(vive, hands,
      {{"input/system/click", B},
       {"input/squeeze/click", B},
       {"input/menu/click", B},
       {"input/trigger/click", B},
       {"input/trigger/value", S},
       {"input/trackpad/x", A},
       {"input/trackpad/y", A},
       {"input/trackpad/click", B},
       {"input/trackpad/touch", B},
       {"input/grip/pose", P},
       {"input/aim/pose", P},
       {"output/haptic", H}});
  profiles.push_back(vive);

  Profile vivePro{"/interaction_profiles/htc/vive_pro", "Vive Pro", {kHead}, {}};
  add(vivePro, {kHead},
      {{"input/system/click", B},
       {"input/volume_up/click", B},
       {"input/volume_down/click", B},
       {"input/mute_mic/click", B}});
  profiles.push_back(vivePro);

  Profile wmr{"/interaction_profiles/microsoft/motion_controller", "Mixed Reality Motion Controller", hands, {}};
  add(wmr, hands,
      {{"input/menu/click", B},
       {"input/squeeze/click", B},
       {"input/trigger/value", S},
       {"input/thumbstick/x", A},
       {"input/thumbstick/y", A},
       {"input/thumbstick/click", B},
       {"input/trackpad/x", A},
       {"input/trackpad/y", A},
       {"input/trackpad/click", B},
       {"input/trackpad/touch", B},
       {"input/grip/pose", P},
       {"input/aim/pose", P},
       {"output/haptic", H}});
  profiles.push_back(wmr);

  Profile xbox{"/interaction_profiles/microsoft/xbox_controller", "Xbox Controller", {kGamepad}, {}};
  add(xbox, {kGamepad},
      {{"input/menu/click", B},
       {"input/view/click", B},
       {"input/a/click", B},
       {"input/b/click", B},
       {"input/x/click", B},
       {"input/y/click", B},
       {"input/dpad_down/click", B},
       {"input/dpad_right/click", B},
       {"input/dpad_up/click", B},
       {"input/dpad_left/click", B},
       {"input/shoulder_left/click", B},
       {"input/shoulder_right/click", B},
       {"input/thumbstick_left/click", B},
       {"input/thumbstick_right/click", B},
       {"input/trigger_left/value", S},
       {"input/trigger_right/value", S},
       {"input/thumbstick_left/x", A},
       {"input/thumbstick_left/y", A},
       {"input/thumbstick_right/x", A},
       {"input/thumbstick_right/y", A},
       {"output/haptic_left", H},
       {"output/haptic_right", H},
       {"output/haptic_left_trigger", H},
       {"output/haptic_right_trigger", H}});
  profiles.push_back(xbox);

  Profile go{"/interaction_profiles/oculus/go_controller", "Oculus Go Controller", hands, {}};
  add(go, hands,
      {{"input/system/click", B},
       {"input/trigger/click", B},
       {"input/back/click", B},
       {"input/trackpad/x", A},
       {"input/trackpad/y", A},
       {"input/trackpad/click", B},
       {"input/trackpad/touch", B},
       {"input/grip/pose", P},
       {"input/aim/pose", P}});
  profiles.push_back(go);

  Profile touch{"/interaction_profiles/oculus/touch_controller", "Oculus Touch Controller", hands, {}};
  add(touch, {kLeft},
      {{"input/x/click", B},
       {"input/x/touch", B},
       {"input/y/click", B},
       {"input/y/touch", B},
       {"input/menu/click", B}});
  add(touch, {kRight},
      {{"input/a/click", B},
       {"input/a/touch", B},
       {"input/b/click", B},
       {"input/b/touch", B},
       {"input/system/click", B}});
  add(touch, hands,
      {{"input/squeeze/value", S},
       {"input/trigger/value", S},
       {"input/trigger/touch", B},
       {"input/thumbstick/x", A},
       {"input/thumbstick/y", A},
       {"input/thumbstick/click", B},
       {"input/thumbstick/touch", B},
       {"input/thumbrest/touch", B},
       {"input/grip/pose", P},
       {"input/aim/pose", P},
       {"output/haptic", H}});
  profiles.push_back(touch);

  Profile index{"/interaction_profiles/valve/index_controller", "Index Controller", hands, {}};
  add(index, hands, {{"input/system/click", B},   {"input/system/touch", B},     {"input/a/click", B},
                     {"input/a/touch", B},        {"input/b/click", B},          {"input/b/touch", B},
                     {"input/squeeze/value", S},  {"input/squeeze/force", S},    {"input/trigger/click", B},
                     {"input/trigger/value", S},  {"input/trigger/touch", B},    {"input/thumbstick/x", A},
                     {"input/thumbstick/y", A},   {"input/thumbstick/click", B}, {"input/thumbstick/touch", B},
                     {"input/trackpad/x", A},     {"input/trackpad/y", A},       {"input/trackpad/force", S},
                     {"input/trackpad/touch", B}, {"input/grip/pose", P},        {"input/aim/pose", P},
                     {"output/haptic", H}});
  profiles.push_back(index);
  return profiles;
}

const std::vector<Profile>& profiles() {
  static const std::vector<Profile> list = buildProfiles();
  return list;
}

const Profile* findProfile(const std::string& path) {
  for (const Profile& p : profiles()) {
    if (p.path == path) return &p;
  }
  return nullptr;
}

// One input source resolved from a binding path for an action type.
struct Source {
  std::string userPath;
  std::string component;  // the full component path ("input/trigger/value"); "input/thumbstick" for a 2D source
  Kind kind = Kind::Boolean;
  bool vector = false;  // an identifier with x and y, read as one 2D value
};

// Splits a binding path into user path and rest, and resolves it against the profile: a component
// path as it is, an identifier path ("input/trigger") to the component that suits the action type
// (spec 11.4: click for booleans, value for floats, x/y for vectors, pose for poses).
bool resolve(const Profile& profile, const std::string& path, XrActionType type, Source& source, bool& validPath) {
  validPath = false;
  for (const std::string& user : profile.userPaths) {
    if (path.size() <= user.size() + 1 || path.compare(0, user.size(), user) != 0 || path[user.size()] != '/') continue;
    const std::string rest = path.substr(user.size() + 1);
    std::vector<const Component*> under;  // components of this identifier for this user path
    const Component* exact = nullptr;
    for (const Component& c : profile.components) {
      if (std::find(c.userPaths.begin(), c.userPaths.end(), user) == c.userPaths.end()) continue;
      if (c.path == rest) exact = &c;
      if (c.path.size() > rest.size() && c.path.compare(0, rest.size(), rest) == 0 && c.path[rest.size()] == '/') {
        under.push_back(&c);
      }
    }
    if (!exact && under.empty()) return false;
    validPath = true;
    source.userPath = user;
    if (exact) {
      source.component = exact->path;
      source.kind = exact->kind;
      return true;
    }
    auto pick = [&](std::initializer_list<const char*> names) -> const Component* {
      for (const char* name : names) {
        for (const Component* c : under) {
          if (c->path == rest + "/" + name) return c;
        }
      }
      return nullptr;
    };
    const Component* chosen = nullptr;
    switch (type) {
      case XR_ACTION_TYPE_BOOLEAN_INPUT: chosen = pick({"click", "value", "force", "touch"}); break;
      case XR_ACTION_TYPE_FLOAT_INPUT: chosen = pick({"value", "force", "click", "touch"}); break;
      case XR_ACTION_TYPE_POSE_INPUT: chosen = pick({"pose"}); break;
      case XR_ACTION_TYPE_VECTOR2F_INPUT:
        if (pick({"x"}) && pick({"y"})) {
          source.component = rest;
          source.kind = Kind::Axis;
          source.vector = true;
          return true;
        }
        break;
      default: break;
    }
    if (!chosen) return false;
    source.component = chosen->path;
    source.kind = chosen->kind;
    return true;
  }
  return false;
}

int handIndex(const std::string& userPath) {
  if (userPath == kLeft) return 0;
  if (userPath == kRight) return 1;
  return -1;
}

// The scripted value of a component (README: "Controllers"); anything without a scripted
// counterpart (gamepad, head buttons) reads as released.
double scalarValue(const HandState& h, const std::string& component) {
  auto is = [&](const char* c) { return component == c; };
  if (is("input/select/click")) return h.select;
  if (is("input/menu/click") || is("input/back/click")) return h.menu;
  if (is("input/system/click") || is("input/system/touch")) return h.system;
  if (is("input/trigger/value")) return h.trigger;
  if (is("input/trigger/click")) return h.select;
  if (is("input/trigger/touch")) return h.select || h.trigger > 0;
  if (is("input/squeeze/value") || is("input/squeeze/force")) return h.squeeze;
  if (is("input/squeeze/click")) return h.squeeze >= 0.5;
  if (is("input/thumbstick/x")) return h.thumbstick[0];
  if (is("input/thumbstick/y")) return h.thumbstick[1];
  if (is("input/thumbstick/click")) return h.thumbstickClick;
  if (is("input/thumbstick/touch"))
    return h.thumbstickTouch || h.thumbstickClick || h.thumbstick[0] != 0 || h.thumbstick[1] != 0;
  if (is("input/trackpad/x")) return h.trackpad[0];
  if (is("input/trackpad/y")) return h.trackpad[1];
  if (is("input/trackpad/click")) return h.trackpadClick;
  if (is("input/trackpad/force")) return h.trackpadClick ? 1.0 : 0.0;
  if (is("input/trackpad/touch")) return h.trackpadTouch || h.trackpadClick || h.trackpad[0] != 0 || h.trackpad[1] != 0;
  if (is("input/a/click") || is("input/a/touch")) return h.a;
  if (is("input/b/click") || is("input/b/touch")) return h.b;
  if (is("input/x/click") || is("input/x/touch")) return h.x;
  if (is("input/y/click") || is("input/y/touch")) return h.y;
  if (is("input/thumbrest/touch")) return h.thumbrest;
  return 0;
}

constexpr double kPressThreshold = 0.5;  // a float source read by a boolean action

bool validName(const char* name, size_t capacity) {
  const size_t n = strnlen(name, capacity);
  if (n == 0 || n == capacity) return false;
  for (size_t i = 0; i < n; ++i) {
    const char c = name[i];
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.')) return false;
  }
  return true;
}
bool validLocalizedName(const char* name, size_t capacity) {
  const size_t n = strnlen(name, capacity);
  return n > 0 && n < capacity;
}

Instance& instanceFor(const Session& session) { return *instanceOf(session); }

bool actionAttached(const Session& session, const Action& action) {
  return session.attached && std::find(session.attachedSets.begin(), session.attachedSets.end(), action.actionSet) !=
                                 session.attachedSets.end();
}

bool actionSetActive(const Session& session, const Action& action, XrPath& setSubaction) {
  for (size_t i = 0; i < session.activeSets.size(); ++i) {
    if (session.activeSets[i] == action.actionSet) {
      setSubaction = session.activeSetSubactions[i];
      return true;
    }
  }
  return false;
}

// Sources of an action for one subaction path (XR_NULL_PATH: all), within the active set's own
// subaction filter.
std::vector<Source> sourcesFor(const Session& session, const Action& action, XrPath subaction) {
  std::vector<Source> out;
  const Instance& instance = instanceFor(session);
  const std::string* profilePath = instance.pathString(session.currentProfile);
  const Profile* profile = profilePath ? findProfile(*profilePath) : nullptr;
  if (!profile) return out;
  XrPath setSubaction = XR_NULL_PATH;
  if (!actionSetActive(session, action, setSubaction)) return out;
  for (const Binding& b : session.bindings) {
    if (b.action != action.id) continue;
    const std::string* path = instance.pathString(b.path);
    Source s;
    bool valid = false;
    if (!path || !resolve(*profile, *path, action.type, s, valid)) continue;
    for (XrPath filter : {subaction, setSubaction}) {
      const std::string* f = instance.pathString(filter);
      if (filter != XR_NULL_PATH && (!f || *f != s.userPath)) s.userPath.clear();
    }
    if (!s.userPath.empty()) out.push_back(s);
  }
  return out;
}

XrResult checkSubaction(const Instance& instance, const Action& action, XrPath subaction) {
  if (subaction == XR_NULL_PATH) return XR_SUCCESS;
  if (!instance.pathString(subaction)) return XR_ERROR_PATH_INVALID;
  if (std::find(action.subactionPaths.begin(), action.subactionPaths.end(), subaction) == action.subactionPaths.end()) {
    return XR_ERROR_PATH_UNSUPPORTED;
  }
  return XR_SUCCESS;
}

// Shared opening of the xrGetActionState* functions.
XrResult lookupActionForState(XrSession handle, const XrActionStateGetInfo* getInfo, XrActionType type,
                              Session*& session, Action*& action) {
  Instance* instance = nullptr;
  if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
  if (!hasType(getInfo, XR_TYPE_ACTION_STATE_GET_INFO)) return XR_ERROR_VALIDATION_FAILURE;
  action = find(runtime().actions, idOf(getInfo->action));
  if (!action || action->instance != instance->id) return XR_ERROR_HANDLE_INVALID;
  if (!actionAttached(*session, *action)) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
  if (action->type != type) return XR_ERROR_ACTION_TYPE_MISMATCH;
  return checkSubaction(*instance, *action, getInfo->subactionPath);
}

const ActionState& stateOf(const Session& session, uint64_t action, XrPath subaction) {
  static const ActionState inactive;
  auto it = session.actionStates.find({action, subaction});
  return it == session.actionStates.end() ? inactive : it->second;
}

std::string titleCase(const std::string& text) {
  std::string out;
  bool start = true;
  for (char c : text) {
    if (c == '_' || c == '/') {
      out += ' ';
      start = true;
    } else {
      out += start ? char(std::toupper(static_cast<unsigned char>(c))) : c;
      start = false;
    }
  }
  return out;
}

}  // namespace

bool isKnownInteractionProfile(const std::string& path) { return findProfile(path) != nullptr; }

bool isValidTopLevelUserPath(const std::string& path) {
  return path == kLeft || path == kRight || path == kHead || path == kGamepad || path == "/user/treadmill";
}

void destroyActionSet(uint64_t id) {
  Runtime& rt = runtime();
  ActionSet* set = find(rt.actionSets, id);
  if (!set) return;
  for (uint64_t action : set->actions) rt.actions.erase(action);
  if (Instance* instance = find(rt.instances, set->instance)) {
    auto& list = instance->actionSets;
    list.erase(std::remove(list.begin(), list.end(), id), list.end());
  }
  rt.actionSets.erase(id);
}

bool actionPoseInStage(const Session& session, uint64_t actionId, XrPath subaction, XrTime time, Pose& pose) {
  const Action* action = find(runtime().actions, actionId);
  if (!action || !session.focusedAtSync) return false;
  const Instance& instance = instanceFor(session);
  for (const Source& s : sourcesFor(session, *action, subaction)) {
    const int hand = handIndex(s.userPath);
    if (hand < 0 || s.kind != Kind::Pose) continue;
    const HandState h = instance.script.handAt(hand, frameAt(instance.script, time));
    if (!h.present) continue;
    pose = s.component == "input/aim/pose" ? h.aim : h.grip;
    return true;
  }
  return false;
}

// ---- action sets and actions ---------------------------------------------------------------

XrResult CreateActionSet(XrInstance handle, const XrActionSetCreateInfo* createInfo, XrActionSet* setOut) {
  return guarded("xrCreateActionSet", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!hasType(createInfo, XR_TYPE_ACTION_SET_CREATE_INFO) || !setOut) return XR_ERROR_VALIDATION_FAILURE;
    if (!validName(createInfo->actionSetName, XR_MAX_ACTION_SET_NAME_SIZE)) return XR_ERROR_NAME_INVALID;
    if (!validLocalizedName(createInfo->localizedActionSetName, XR_MAX_LOCALIZED_ACTION_SET_NAME_SIZE)) {
      return XR_ERROR_LOCALIZED_NAME_INVALID;
    }
    Runtime& rt = runtime();
    for (uint64_t id : instance->actionSets) {
      const ActionSet* other = find(rt.actionSets, id);
      if (other->name == createInfo->actionSetName) return XR_ERROR_NAME_DUPLICATED;
      if (other->localizedName == createInfo->localizedActionSetName) return XR_ERROR_LOCALIZED_NAME_DUPLICATED;
    }
    auto set = std::make_unique<ActionSet>();
    set->id = rt.nextId++;
    set->instance = instance->id;
    set->name = createInfo->actionSetName;
    set->localizedName = createInfo->localizedActionSetName;
    set->priority = createInfo->priority;
    instance->actionSets.push_back(set->id);
    *setOut = toHandle<XrActionSet>(set->id);
    rt.actionSets.emplace(set->id, std::move(set));
    return XR_SUCCESS;
  });
}

XrResult DestroyActionSet(XrActionSet handle) {
  return guarded("xrDestroyActionSet", [&] {
    if (!find(runtime().actionSets, idOf(handle))) return XR_ERROR_HANDLE_INVALID;
    destroyActionSet(idOf(handle));
    return XR_SUCCESS;
  });
}

XrResult CreateAction(XrActionSet setHandle, const XrActionCreateInfo* createInfo, XrAction* actionOut) {
  return guarded("xrCreateAction", [&] {
    Runtime& rt = runtime();
    ActionSet* set = find(rt.actionSets, idOf(setHandle));
    if (!set) return XR_ERROR_HANDLE_INVALID;
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(toHandle<XrInstance>(set->instance), instance); XR_FAILED(r)) return r;
    if (!hasType(createInfo, XR_TYPE_ACTION_CREATE_INFO) || !actionOut) return XR_ERROR_VALIDATION_FAILURE;
    if (set->attached) return XR_ERROR_ACTIONSETS_ALREADY_ATTACHED;
    if (!validName(createInfo->actionName, XR_MAX_ACTION_NAME_SIZE)) return XR_ERROR_NAME_INVALID;
    if (!validLocalizedName(createInfo->localizedActionName, XR_MAX_LOCALIZED_ACTION_NAME_SIZE)) {
      return XR_ERROR_LOCALIZED_NAME_INVALID;
    }
    switch (createInfo->actionType) {
      case XR_ACTION_TYPE_BOOLEAN_INPUT:
      case XR_ACTION_TYPE_FLOAT_INPUT:
      case XR_ACTION_TYPE_VECTOR2F_INPUT:
      case XR_ACTION_TYPE_POSE_INPUT:
      case XR_ACTION_TYPE_VIBRATION_OUTPUT: break;
      default: return XR_ERROR_VALIDATION_FAILURE;
    }
    for (uint64_t id : set->actions) {
      const Action* other = find(rt.actions, id);
      if (other->name == createInfo->actionName) return XR_ERROR_NAME_DUPLICATED;
      if (other->localizedName == createInfo->localizedActionName) return XR_ERROR_LOCALIZED_NAME_DUPLICATED;
    }
    if (createInfo->countSubactionPaths > 0 && !createInfo->subactionPaths) return XR_ERROR_VALIDATION_FAILURE;
    std::vector<XrPath> subactions;
    for (uint32_t i = 0; i < createInfo->countSubactionPaths; ++i) {
      const XrPath p = createInfo->subactionPaths[i];
      const std::string* text = instance->pathString(p);
      if (!text) return XR_ERROR_PATH_INVALID;
      if (!isValidTopLevelUserPath(*text)) return XR_ERROR_PATH_UNSUPPORTED;
      if (std::find(subactions.begin(), subactions.end(), p) != subactions.end()) return XR_ERROR_PATH_UNSUPPORTED;
      subactions.push_back(p);
    }
    auto action = std::make_unique<Action>();
    action->id = rt.nextId++;
    action->actionSet = set->id;
    action->instance = instance->id;
    action->name = createInfo->actionName;
    action->localizedName = createInfo->localizedActionName;
    action->type = createInfo->actionType;
    action->subactionPaths = std::move(subactions);
    set->actions.push_back(action->id);
    *actionOut = toHandle<XrAction>(action->id);
    rt.actions.emplace(action->id, std::move(action));
    return XR_SUCCESS;
  });
}

XrResult DestroyAction(XrAction handle) {
  return guarded("xrDestroyAction", [&] {
    Runtime& rt = runtime();
    Action* action = find(rt.actions, idOf(handle));
    if (!action) return XR_ERROR_HANDLE_INVALID;
    if (ActionSet* set = find(rt.actionSets, action->actionSet)) {
      set->actions.erase(std::remove(set->actions.begin(), set->actions.end(), action->id), set->actions.end());
    }
    rt.actions.erase(action->id);
    return XR_SUCCESS;
  });
}

// ---- bindings and attachment ---------------------------------------------------------------

XrResult SuggestInteractionProfileBindings(XrInstance handle, const XrInteractionProfileSuggestedBinding* suggested) {
  return guarded("xrSuggestInteractionProfileBindings", [&] {
    Instance* instance = nullptr;
    if (XrResult r = lookupInstance(handle, instance); XR_FAILED(r)) return r;
    if (!hasType(suggested, XR_TYPE_INTERACTION_PROFILE_SUGGESTED_BINDING)) return XR_ERROR_VALIDATION_FAILURE;
    if (suggested->countSuggestedBindings == 0 || !suggested->suggestedBindings) return XR_ERROR_VALIDATION_FAILURE;
    const std::string* profilePath = instance->pathString(suggested->interactionProfile);
    if (!profilePath) return XR_ERROR_PATH_INVALID;
    const Profile* profile = findProfile(*profilePath);
    if (!profile) return XR_ERROR_PATH_UNSUPPORTED;
    std::vector<Binding> list;
    for (uint32_t i = 0; i < suggested->countSuggestedBindings; ++i) {
      const XrActionSuggestedBinding& b = suggested->suggestedBindings[i];
      const Action* action = find(runtime().actions, idOf(b.action));
      if (!action || action->instance != instance->id) return XR_ERROR_HANDLE_INVALID;
      const std::string* path = instance->pathString(b.binding);
      if (!path) return XR_ERROR_PATH_INVALID;
      Source source;
      bool validPath = false;
      resolve(*profile, *path, action->type, source, validPath);
      if (!validPath) {
        logError("xrSuggestInteractionProfileBindings", *path + " is not a path of " + *profilePath);
        return XR_ERROR_PATH_UNSUPPORTED;
      }
      list.push_back({action->id, b.binding});
    }
    if (instance->anySessionAttached) return XR_ERROR_ACTIONSETS_ALREADY_ATTACHED;
    instance->suggestedBindings[suggested->interactionProfile] = std::move(list);  // replaces earlier ones
    return XR_SUCCESS;
  });
}

XrResult AttachSessionActionSets(XrSession handle, const XrSessionActionSetsAttachInfo* attachInfo) {
  return guarded("xrAttachSessionActionSets", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(attachInfo, XR_TYPE_SESSION_ACTION_SETS_ATTACH_INFO)) return XR_ERROR_VALIDATION_FAILURE;
    if (attachInfo->countActionSets == 0 || !attachInfo->actionSets) return XR_ERROR_VALIDATION_FAILURE;
    std::vector<uint64_t> sets;
    for (uint32_t i = 0; i < attachInfo->countActionSets; ++i) {
      ActionSet* set = find(runtime().actionSets, idOf(attachInfo->actionSets[i]));
      if (!set || set->instance != instance->id) return XR_ERROR_HANDLE_INVALID;
      sets.push_back(set->id);
    }
    if (session->attached) return XR_ERROR_ACTIONSETS_ALREADY_ATTACHED;
    for (uint64_t id : sets) find(runtime().actionSets, id)->attached = true;
    session->attached = true;
    session->attachedSets = std::move(sets);
    instance->anySessionAttached = true;
    return sessionSuccess(*session);
  });
}

XrResult GetCurrentInteractionProfile(XrSession handle, XrPath topLevelUserPath, XrInteractionProfileState* state) {
  return guarded("xrGetCurrentInteractionProfile", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(state, XR_TYPE_INTERACTION_PROFILE_STATE)) return XR_ERROR_VALIDATION_FAILURE;
    const std::string* user = instance->pathString(topLevelUserPath);
    if (!user) return XR_ERROR_PATH_INVALID;
    if (!isValidTopLevelUserPath(*user)) return XR_ERROR_PATH_UNSUPPORTED;
    if (!session->attached) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
    state->interactionProfile = handIndex(*user) >= 0 ? session->currentProfile : XR_NULL_PATH;
    return sessionSuccess(*session);
  });
}

// ---- syncing and states --------------------------------------------------------------------

XrResult SyncActions(XrSession handle, const XrActionsSyncInfo* syncInfo) {
  return guarded("xrSyncActions", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(syncInfo, XR_TYPE_ACTIONS_SYNC_INFO)) return XR_ERROR_VALIDATION_FAILURE;
    if (syncInfo->countActiveActionSets > 0 && !syncInfo->activeActionSets) return XR_ERROR_VALIDATION_FAILURE;
    std::vector<uint64_t> active;
    std::vector<XrPath> activeSubactions;
    for (uint32_t i = 0; i < syncInfo->countActiveActionSets; ++i) {
      const XrActiveActionSet& a = syncInfo->activeActionSets[i];
      ActionSet* set = find(runtime().actionSets, idOf(a.actionSet));
      if (!set || set->instance != instance->id) return XR_ERROR_HANDLE_INVALID;
      if (std::find(session->attachedSets.begin(), session->attachedSets.end(), set->id) ==
          session->attachedSets.end()) {
        return XR_ERROR_ACTIONSET_NOT_ATTACHED;
      }
      if (a.subactionPath != XR_NULL_PATH) {
        const std::string* p = instance->pathString(a.subactionPath);
        if (!p) return XR_ERROR_PATH_INVALID;
        if (!isValidTopLevelUserPath(*p)) return XR_ERROR_PATH_UNSUPPORTED;
      }
      active.push_back(set->id);
      activeSubactions.push_back(a.subactionPath);
    }
    if (!session->attached) return XR_ERROR_ACTIONSET_NOT_ATTACHED;

    // The scripted device connects at the first sync (README: "Controllers").
    if (!session->profileDetermined) {
      session->profileDetermined = true;
      const std::string& scripted = instance->script.interactionProfile;
      if (!scripted.empty()) {
        const XrPath profile = instance->internPath(scripted);
        auto it = instance->suggestedBindings.find(profile);
        if (it != instance->suggestedBindings.end()) {
          session->currentProfile = profile;
          session->bindings = it->second;
          XrEventDataInteractionProfileChanged event{};
          event.type = XR_TYPE_EVENT_DATA_INTERACTION_PROFILE_CHANGED;
          event.session = toHandle<XrSession>(session->id);
          queueEvent(*instance, &event, sizeof(event), session->id);
        }
      }
    }

    const bool focused = session->state == XR_SESSION_STATE_FOCUSED;
    session->activeSets = focused ? active : std::vector<uint64_t>{};
    session->activeSetSubactions = focused ? activeSubactions : std::vector<XrPath>{};
    session->focusedAtSync = focused;
    const XrTime now = currentTime(*instance);
    const double frame = frameAt(instance->script, now);
    HandState hands[2] = {instance->script.handAt(0, frame), instance->script.handAt(1, frame)};

    for (uint64_t setId : session->attachedSets) {
      const ActionSet* set = find(runtime().actionSets, setId);
      if (!set) continue;
      for (uint64_t actionId : set->actions) {
        const Action* action = find(runtime().actions, actionId);
        if (!action || action->type == XR_ACTION_TYPE_VIBRATION_OUTPUT) continue;
        std::vector<XrPath> keys{XR_NULL_PATH};
        keys.insert(keys.end(), action->subactionPaths.begin(), action->subactionPaths.end());
        for (XrPath key : keys) {
          ActionState next;
          for (const Source& s : sourcesFor(*session, *action, key)) {
            const int hand = handIndex(s.userPath);
            if (hand >= 0 && !hands[hand].present) continue;
            const HandState none{};
            const HandState& h = hand >= 0 ? hands[hand] : none;
            // Several sources combine as the spec says (11.5.1): booleans OR, floats by the
            // largest magnitude, vectors by the longest.
            switch (action->type) {
              case XR_ACTION_TYPE_BOOLEAN_INPUT:
                if (s.kind == Kind::Boolean || s.kind == Kind::Scalar) {
                  next.active = true;
                  next.boolean = next.boolean || scalarValue(h, s.component) >= kPressThreshold;
                }
                break;
              case XR_ACTION_TYPE_FLOAT_INPUT:
                if (s.kind == Kind::Boolean || s.kind == Kind::Scalar || (s.kind == Kind::Axis && !s.vector)) {
                  next.active = true;
                  const float v = float(scalarValue(h, s.component));
                  if (std::abs(v) > std::abs(next.scalar)) next.scalar = v;
                }
                break;
              case XR_ACTION_TYPE_VECTOR2F_INPUT:
                if (s.vector) {
                  next.active = true;
                  const XrVector2f v{float(scalarValue(h, s.component + "/x")),
                                     float(scalarValue(h, s.component + "/y"))};
                  if (v.x * v.x + v.y * v.y > next.vector.x * next.vector.x + next.vector.y * next.vector.y)
                    next.vector = v;
                }
                break;
              case XR_ACTION_TYPE_POSE_INPUT:
                if (s.kind == Kind::Pose) next.active = true;
                break;
              default: break;
            }
          }
          const ActionState& previous = stateOf(*session, action->id, key);
          const bool changed = next.active && previous.active &&
                               (next.boolean != previous.boolean || next.scalar != previous.scalar ||
                                next.vector.x != previous.vector.x || next.vector.y != previous.vector.y);
          next.changed = changed;
          next.lastChange = !next.active ? 0 : (changed || !previous.active) ? now : previous.lastChange;
          session->actionStates[{action->id, key}] = next;
        }
      }
    }
    if (!focused) return XR_SESSION_NOT_FOCUSED;
    return sessionSuccess(*session);
  });
}

XrResult GetActionStateBoolean(XrSession handle, const XrActionStateGetInfo* getInfo, XrActionStateBoolean* state) {
  return guarded("xrGetActionStateBoolean", [&] {
    Session* session = nullptr;
    Action* action = nullptr;
    if (XrResult r = lookupActionForState(handle, getInfo, XR_ACTION_TYPE_BOOLEAN_INPUT, session, action); XR_FAILED(r))
      return r;
    if (!hasType(state, XR_TYPE_ACTION_STATE_BOOLEAN)) return XR_ERROR_VALIDATION_FAILURE;
    const ActionState& s = stateOf(*session, action->id, getInfo->subactionPath);
    state->currentState = s.boolean ? XR_TRUE : XR_FALSE;
    state->changedSinceLastSync = s.changed ? XR_TRUE : XR_FALSE;
    state->lastChangeTime = s.lastChange;
    state->isActive = s.active ? XR_TRUE : XR_FALSE;
    return sessionSuccess(*session);
  });
}

XrResult GetActionStateFloat(XrSession handle, const XrActionStateGetInfo* getInfo, XrActionStateFloat* state) {
  return guarded("xrGetActionStateFloat", [&] {
    Session* session = nullptr;
    Action* action = nullptr;
    if (XrResult r = lookupActionForState(handle, getInfo, XR_ACTION_TYPE_FLOAT_INPUT, session, action); XR_FAILED(r))
      return r;
    if (!hasType(state, XR_TYPE_ACTION_STATE_FLOAT)) return XR_ERROR_VALIDATION_FAILURE;
    const ActionState& s = stateOf(*session, action->id, getInfo->subactionPath);
    state->currentState = s.scalar;
    state->changedSinceLastSync = s.changed ? XR_TRUE : XR_FALSE;
    state->lastChangeTime = s.lastChange;
    state->isActive = s.active ? XR_TRUE : XR_FALSE;
    return sessionSuccess(*session);
  });
}

XrResult GetActionStateVector2f(XrSession handle, const XrActionStateGetInfo* getInfo, XrActionStateVector2f* state) {
  return guarded("xrGetActionStateVector2f", [&] {
    Session* session = nullptr;
    Action* action = nullptr;
    if (XrResult r = lookupActionForState(handle, getInfo, XR_ACTION_TYPE_VECTOR2F_INPUT, session, action);
        XR_FAILED(r))
      return r;
    if (!hasType(state, XR_TYPE_ACTION_STATE_VECTOR2F)) return XR_ERROR_VALIDATION_FAILURE;
    const ActionState& s = stateOf(*session, action->id, getInfo->subactionPath);
    state->currentState = s.vector;
    state->changedSinceLastSync = s.changed ? XR_TRUE : XR_FALSE;
    state->lastChangeTime = s.lastChange;
    state->isActive = s.active ? XR_TRUE : XR_FALSE;
    return sessionSuccess(*session);
  });
}

XrResult GetActionStatePose(XrSession handle, const XrActionStateGetInfo* getInfo, XrActionStatePose* state) {
  return guarded("xrGetActionStatePose", [&] {
    Session* session = nullptr;
    Action* action = nullptr;
    if (XrResult r = lookupActionForState(handle, getInfo, XR_ACTION_TYPE_POSE_INPUT, session, action); XR_FAILED(r))
      return r;
    if (!hasType(state, XR_TYPE_ACTION_STATE_POSE)) return XR_ERROR_VALIDATION_FAILURE;
    state->isActive = stateOf(*session, action->id, getInfo->subactionPath).active ? XR_TRUE : XR_FALSE;
    return sessionSuccess(*session);
  });
}

XrResult CreateActionSpace(XrSession handle, const XrActionSpaceCreateInfo* createInfo, XrSpace* spaceOut) {
  return guarded("xrCreateActionSpace", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(createInfo, XR_TYPE_ACTION_SPACE_CREATE_INFO) || !spaceOut) return XR_ERROR_VALIDATION_FAILURE;
    const Action* action = find(runtime().actions, idOf(createInfo->action));
    if (!action || action->instance != instance->id) return XR_ERROR_HANDLE_INVALID;
    if (action->type != XR_ACTION_TYPE_POSE_INPUT) return XR_ERROR_ACTION_TYPE_MISMATCH;
    if (XrResult r = checkSubaction(*instance, *action, createInfo->subactionPath); XR_FAILED(r)) return r;
    const XrQuaternionf& q = createInfo->poseInActionSpace.orientation;
    const double n = std::sqrt(double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z + double(q.w) * q.w);
    if (!(std::abs(n - 1.0) < 1e-2)) return XR_ERROR_POSE_INVALID;
    auto space = std::make_unique<Space>();
    Runtime& rt = runtime();
    space->id = rt.nextId++;
    space->session = session->id;
    space->isAction = true;
    space->action = action->id;
    space->subaction = createInfo->subactionPath;
    space->pose = fromXr(createInfo->poseInActionSpace);
    space->pose.orientation = normalized(space->pose.orientation);
    session->spaces.push_back(space->id);
    *spaceOut = toHandle<XrSpace>(space->id);
    rt.spaces.emplace(space->id, std::move(space));
    return sessionSuccess(*session);
  });
}

XrResult EnumerateBoundSourcesForAction(XrSession handle, const XrBoundSourcesForActionEnumerateInfo* info,
                                        uint32_t capacity, uint32_t* countOutput, XrPath* sources) {
  return guarded("xrEnumerateBoundSourcesForAction", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(info, XR_TYPE_BOUND_SOURCES_FOR_ACTION_ENUMERATE_INFO)) return XR_ERROR_VALIDATION_FAILURE;
    const Action* action = find(runtime().actions, idOf(info->action));
    if (!action || action->instance != instance->id) return XR_ERROR_HANDLE_INVALID;
    if (!actionAttached(*session, *action)) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
    std::vector<XrPath> list;
    const std::string* profilePath = instance->pathString(session->currentProfile);
    if (const Profile* profile = profilePath ? findProfile(*profilePath) : nullptr) {
      for (const Binding& b : session->bindings) {
        if (b.action != action->id) continue;
        Source s;
        bool valid = false;
        if (!resolve(*profile, *instance->pathString(b.path), action->type, s, valid)) continue;
        const XrPath p = instance->internPath(s.userPath + "/" + s.component);
        if (std::find(list.begin(), list.end(), p) == list.end()) list.push_back(p);
      }
    }
    const XrResult r = twoCall(capacity, countOutput, sources, list.size(), [&](size_t i) {
      sources[i] = list[i];
      return XR_SUCCESS;
    });
    return XR_FAILED(r) ? r : sessionSuccess(*session);
  });
}

XrResult GetInputSourceLocalizedName(XrSession handle, const XrInputSourceLocalizedNameGetInfo* getInfo,
                                     uint32_t capacity, uint32_t* countOutput, char* buffer) {
  return guarded("xrGetInputSourceLocalizedName", [&] {
    Session* session = nullptr;
    Instance* instance = nullptr;
    if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
    if (!hasType(getInfo, XR_TYPE_INPUT_SOURCE_LOCALIZED_NAME_GET_INFO)) return XR_ERROR_VALIDATION_FAILURE;
    const XrInputSourceLocalizedNameFlags known = XR_INPUT_SOURCE_LOCALIZED_NAME_USER_PATH_BIT |
                                                  XR_INPUT_SOURCE_LOCALIZED_NAME_INTERACTION_PROFILE_BIT |
                                                  XR_INPUT_SOURCE_LOCALIZED_NAME_COMPONENT_BIT;
    if (getInfo->whichComponents == 0 || (getInfo->whichComponents & ~known)) return XR_ERROR_VALIDATION_FAILURE;
    const std::string* source = instance->pathString(getInfo->sourcePath);
    if (!source) return XR_ERROR_PATH_INVALID;
    if (!session->attached) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
    std::string user, component;
    for (const std::string& u : {kLeft, kRight, kHead, kGamepad}) {
      if (source->compare(0, u.size(), u) == 0 && (source->size() == u.size() || (*source)[u.size()] == '/')) {
        user = u == kLeft ? "Left Hand" : u == kRight ? "Right Hand" : u == kHead ? "Head" : "Gamepad";
        if (source->size() > u.size() + 1) {
          component = source->substr(u.size() + 1);
          const size_t slash = component.find('/');
          if (slash != std::string::npos) component = component.substr(slash + 1);  // drop "input/" or "output/"
        }
      }
    }
    if (user.empty()) return XR_ERROR_PATH_UNSUPPORTED;
    std::string name;
    auto append = [&](const std::string& part) {
      if (part.empty()) return;
      if (!name.empty()) name += ' ';
      name += part;
    };
    if (getInfo->whichComponents & XR_INPUT_SOURCE_LOCALIZED_NAME_USER_PATH_BIT) append(user);
    if (getInfo->whichComponents & XR_INPUT_SOURCE_LOCALIZED_NAME_INTERACTION_PROFILE_BIT) {
      const std::string* profilePath = instance->pathString(session->currentProfile);
      if (const Profile* profile = profilePath ? findProfile(*profilePath) : nullptr) append(profile->localizedName);
    }
    if (getInfo->whichComponents & XR_INPUT_SOURCE_LOCALIZED_NAME_COMPONENT_BIT) append(titleCase(component));
    const XrResult r = twoCallString(name, capacity, countOutput, buffer);
    return XR_FAILED(r) ? r : sessionSuccess(*session);
  });
}

// ---- haptics -------------------------------------------------------------------------------

namespace {
XrResult haptic(XrSession handle, const XrHapticActionInfo* info, const XrHapticBaseHeader* feedback, bool stop) {
  Session* session = nullptr;
  Instance* instance = nullptr;
  if (XrResult r = lookupSession(handle, session, instance); XR_FAILED(r)) return r;
  if (!hasType(info, XR_TYPE_HAPTIC_ACTION_INFO)) return XR_ERROR_VALIDATION_FAILURE;
  const Action* action = find(runtime().actions, idOf(info->action));
  if (!action || action->instance != instance->id) return XR_ERROR_HANDLE_INVALID;
  if (!actionAttached(*session, *action)) return XR_ERROR_ACTIONSET_NOT_ATTACHED;
  if (action->type != XR_ACTION_TYPE_VIBRATION_OUTPUT) return XR_ERROR_ACTION_TYPE_MISMATCH;
  if (XrResult r = checkSubaction(*instance, *action, info->subactionPath); XR_FAILED(r)) return r;
  HapticRecord record;
  record.action = action->name;
  if (const std::string* p = instance->pathString(info->subactionPath)) record.subaction = *p;
  record.stop = stop;
  if (!stop) {
    if (!hasType(feedback, XR_TYPE_HAPTIC_VIBRATION)) return XR_ERROR_VALIDATION_FAILURE;
    const auto* vibration = reinterpret_cast<const XrHapticVibration*>(feedback);
    record.duration = vibration->duration;
    record.frequency = vibration->frequency;
    record.amplitude = vibration->amplitude;
  }
  if (session->state != XR_SESSION_STATE_FOCUSED) return XR_SESSION_NOT_FOCUSED;
  session->haptics.push_back(record);  // reported in frames.jsonl
  return sessionSuccess(*session);
}
}  // namespace

XrResult ApplyHapticFeedback(XrSession handle, const XrHapticActionInfo* info, const XrHapticBaseHeader* feedback) {
  return guarded("xrApplyHapticFeedback", [&] { return haptic(handle, info, feedback, false); });
}

XrResult StopHapticFeedback(XrSession handle, const XrHapticActionInfo* info) {
  return guarded("xrStopHapticFeedback", [&] { return haptic(handle, info, nullptr, true); });
}

}  // namespace vvrt::xrrt
