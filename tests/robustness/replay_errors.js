// Inserted first into a page under test (replay_test.cpp): records every uncaught error, unhandled
// rejection and console.error/console.warn call, for the driver to report.
window.gaitgenTestErrors = [];
window.addEventListener('error', function (e) { window.gaitgenTestErrors.push('uncaught: ' + e.message); });
window.addEventListener('unhandledrejection', function (e) { window.gaitgenTestErrors.push('rejection: ' + e.reason); });
['error', 'warn'].forEach(function (level) {
  var original = console[level];
  console[level] = function () {
    window.gaitgenTestErrors.push(level + ': ' + Array.prototype.join.call(arguments, ' '));
    original.apply(console, arguments);
  };
});
