// SPDX-License-Identifier: GPL-3.0-or-later
// plinth report's check that every picture of its page loaded: it counts them on the body
// (data-images, data-broken-images) and, when one did not, says which on the page and on the
// console (embedded in the page at build time).
window.addEventListener('load', function () {
  var images = Array.prototype.slice.call(document.images);
  var broken = images.filter(function (i) { return !(i.complete && i.naturalWidth > 0); });
  document.body.setAttribute('data-images', String(images.length));
  document.body.setAttribute('data-broken-images', String(broken.length));
  if (broken.length > 0) {
    var p = document.getElementById('broken');
    p.textContent = broken.length + ' pictures did not load: ' +
        broken.map(function (i) { return i.getAttribute('src'); }).join(', ');
    p.style.display = 'block';
    console.error('plinth report: ' + p.textContent);
  }
});
