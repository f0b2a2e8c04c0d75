//! Collects what the Khronos validation layer reports, so tests can assert there is nothing.

use ash::vk;
use std::ffi::CStr;
use std::sync::Mutex;

/// Messages of severity warning or error received from the validation layer.
#[derive(Default)]
pub struct ValidationLog {
    messages: Mutex<Vec<String>>,
}

impl ValidationLog {
    pub fn messages(&self) -> Vec<String> {
        match self.messages.lock() {
            Ok(m) => m.clone(),
            Err(poisoned) => poisoned.into_inner().clone(),
        }
    }

    fn push(&self, message: String) {
        match self.messages.lock() {
            Ok(mut m) => m.push(message),
            Err(poisoned) => poisoned.into_inner().push(message),
        }
    }
}

/// Debug-utils callback; `user_data` points at the context's `ValidationLog`.
pub unsafe extern "system" fn debug_callback(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user_data: *mut std::ffi::c_void,
) -> vk::Bool32 {
    if data.is_null() || user_data.is_null() {
        return vk::FALSE;
    }
    // SAFETY: the layer passes a valid callback-data pointer for the duration of the call,
    // and `user_data` is the `ValidationLog` owned by the context, which outlives the messenger.
    let (message, log) = unsafe {
        let data = &*data;
        let message = if data.p_message.is_null() {
            String::from("(no message)")
        } else {
            CStr::from_ptr(data.p_message)
                .to_string_lossy()
                .into_owned()
        };
        (message, &*(user_data as *const ValidationLog))
    };
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR)
        || severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::WARNING)
    {
        log.push(format!("{severity:?}: {message}"));
    }
    vk::FALSE
}
