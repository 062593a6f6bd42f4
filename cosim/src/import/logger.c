/* The FMI 2.0 logger callback of the ACTCCS importer (src/import/logger.rs).
 *
 * fmi2CallbackLogger is printf-style variadic, which stable Rust cannot define. This function
 * formats the message with vsnprintf and hands the finished text to the Rust side,
 * actccs_fmi2_log_message, which appends it to the instance's log (env). It prints nothing.
 */

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void actccs_fmi2_log_message(void *env, const char *instance, int status, const char *category, const char *message);

void actccs_fmi2_logger(void *env, const char *instance, int status, const char *category, const char *message, ...) {
    char small[1024];
    va_list args;
    int length;
    char *large;

    if (message == NULL) {
        actccs_fmi2_log_message(env, instance, status, category, NULL);
        return;
    }

    va_start(args, message);
    length = vsnprintf(small, sizeof small, message, args);
    va_end(args);

    if (length < 0) {
        /* An encoding error in the format: keep the unformatted text rather than nothing. */
        actccs_fmi2_log_message(env, instance, status, category, message);
        return;
    }
    if ((size_t)length < sizeof small) {
        actccs_fmi2_log_message(env, instance, status, category, small);
        return;
    }

    /* Truncated: vsnprintf reported the full length; format again into a buffer that fits. */
    large = malloc((size_t)length + 1);
    if (large == NULL) {
        actccs_fmi2_log_message(env, instance, status, category, small); /* truncated, NUL-terminated */
        return;
    }
    va_start(args, message);
    vsnprintf(large, (size_t)length + 1, message, args);
    va_end(args);
    actccs_fmi2_log_message(env, instance, status, category, large);
    free(large);
}
