/* The FMI 2.0 logger callback: formats the FMU's printf-style message with vsnprintf and hands
 * the text to the Rust side (uav_master_log_text in src/fmi/log.rs). Variadic functions cannot be
 * defined in stable Rust, so this one function is C. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

void uav_master_log_text(void *environment, const char *instance, int status, const char *category,
                         const char *text);

void uav_master_fmi2_logger(void *environment, const char *instance, int status, const char *category,
                            const char *message, ...) {
    char buffer[1024];
    char *text = buffer;
    va_list args, again;
    if (message == NULL) {
        uav_master_log_text(environment, instance, status, category, "");
        return;
    }
    va_start(args, message);
    va_copy(again, args);
    int n = vsnprintf(buffer, sizeof buffer, message, args);
    va_end(args);
    if (n >= (int)sizeof buffer) {
        char *large = malloc((size_t)n + 1);
        if (large != NULL) {
            vsnprintf(large, (size_t)n + 1, message, again);
            text = large;
        }
    }
    va_end(again);
    uav_master_log_text(environment, instance, status, category, n < 0 ? message : text);
    if (text != buffer) {
        free(text);
    }
}
