// Calls to the studio's API: every request carries the session token in a header.
"use strict";
window.Studio = window.Studio || {};
Studio.api = (function () {
  const token = document.querySelector('meta[name="navlang-token"]').content;

  async function call(method, path, body) {
    const options = { method, headers: { "X-Navlang-Token": token } };
    if (body !== undefined) {
      options.headers["Content-Type"] = "application/json";
      options.body = JSON.stringify(body);
    }
    const response = await fetch(path, options);
    const data = await response.json();
    if (!response.ok) {
      const error = new Error(data.error || response.statusText);
      error.status = response.status;
      error.data = data;
      throw error;
    }
    return data;
  }

  // Images are fetched by <img>/Image, which cannot send headers: the token goes in the query.
  function imageUrl(path) { return path + (path.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token); }

  // An image fetched with the header, so that a refusal's message (a broken keyframe image's
  // diagnostic) reaches the page instead of the browser's "cannot be decoded".
  async function blob(path) {
    const response = await fetch(path, { headers: { "X-Navlang-Token": token } });
    if (!response.ok) {
      const data = await response.json().catch(() => ({}));
      const error = new Error(data.error || response.statusText);
      error.status = response.status;
      error.data = data;
      throw error;
    }
    return response.blob();
  }

  return {
    get: path => call("GET", path),
    post: (path, body) => call("POST", path, body),
    blob,
    imageUrl,
  };
})();
