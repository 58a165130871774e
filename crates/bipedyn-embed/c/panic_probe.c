/*
 * The panic handler of the bipedyn static library aborts: it never hangs (the former no_std check looped
 * forever). Linked with the library built with the test-only feature `panic-probe`, whose bipedyn_panic_probe
 * panics on an index out of bounds. A child process calls it; the parent waits at most 10 s and requires the
 * child to have ended by SIGABRT. Exit status 0 when it did, 1 otherwise.
 */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

uint32_t bipedyn_panic_probe(uint32_t index); /* test builds only: not in bipedyn.h */

int main(void) {
    int status = 0, waited;
    struct timespec pause = {0, 10 * 1000 * 1000};
    pid_t child;
    if (bipedyn_panic_probe(1) != 2) {
        fprintf(stderr, "FAIL: the probe does not index as expected\n");
        return 1;
    }
    child = fork();
    if (child < 0) {
        perror("fork");
        return 1;
    }
    if (child == 0) {
        bipedyn_panic_probe(7); /* panics: must abort */
        _exit(3);               /* not reached */
    }
    for (waited = 0; waited < 1000; waited++) { /* 1000 × 10 ms */
        pid_t r = waitpid(child, &status, WNOHANG);
        if (r == child) break;
        nanosleep(&pause, NULL);
    }
    if (waited == 1000) {
        kill(child, SIGKILL);
        waitpid(child, &status, 0);
        fprintf(stderr, "FAIL: a panic hangs (no exit after 10 s)\n");
        return 1;
    }
    if (!WIFSIGNALED(status) || WTERMSIG(status) != SIGABRT) {
        fprintf(stderr, "FAIL: a panic did not abort (status %d)\n", status);
        return 1;
    }
    printf("a panic aborts (SIGABRT after %d ms), it does not hang\n", waited * 10);
    return 0;
}
