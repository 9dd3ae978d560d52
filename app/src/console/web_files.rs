//! Files in the browser: a download is a Blob handed to a temporary link (the browser saves it
//! where it saves downloads); uploads go through the browser's file picker (`menu_ui`).

use wasm_bindgen::JsCast;

/// Offers `text` for download as `name`.
///
/// # Errors
/// The browser's refusal, as text.
pub fn download(name: &str, text: &str) -> Result<(), String> {
    let err = |e: wasm_bindgen::JsValue| {
        e.as_string().unwrap_or_else(|| "the browser refused the download".to_owned())
    };
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let parts = js_sys::Array::of1(&text.into());
    let options = web_sys::BlobPropertyBag::new();
    options.set_type("application/json");
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &options).map_err(err)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(err)?;
    let link = document
        .create_element("a")
        .map_err(err)?
        .dyn_into::<web_sys::HtmlAnchorElement>()
        .map_err(|_| "not a link".to_owned())?;
    link.set_href(&url);
    link.set_download(name);
    link.click();
    web_sys::Url::revoke_object_url(&url).map_err(err)
}
