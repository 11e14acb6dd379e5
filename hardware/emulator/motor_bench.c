/*
 * motor_bench.c - an emulated Arduino Nano (ATmega328P at 16 MHz) on simavr, for the motor firmware.
 *
 * A shared library that sacnav/robot/emulator.py loads with ctypes. It runs the sketch's HEX (the
 * file that would be flashed) or its ELF on simavr's ATmega328P, plays the Jetson as I2C master at
 * a given bus speed, and records every output pin over simulated time.
 *
 * What simavr does here: the CPU, flash, RAM, interrupts, the I/O ports and Timer0 (which drives
 * millis() and therefore the firmware's watchdog). What this file adds, because simavr 1.6 (Debian
 * 12) lacks it:
 *
 *  - The TWI in slave mode. simavr 1.6's TWI is a master with a partial slave: a write never
 *    reports 0x60 (own SLA+W received), its STOP gives 0xA8 instead of 0xA0, so Wire's receive
 *    callback never runs, and a read sends one byte only (no 0xB8); see simavr_twi_probe.c. Its
 *    TWCR handler would also take the slave ISR's TWDR/TWCR writes for master operation. So this
 *    bench replaces the TWCR write handler and drives TWSR, TWDR and the TWI interrupt itself,
 *    following the datasheet's slave receiver (0x60, 0x80/0x88, 0xA0) and slave transmitter (0xA8,
 *    0xB8, 0xC0, 0xC8) status sequences, with the bus at a fixed SCL frequency and clock stretching
 *    while TWINT is set.
 *  - The output-compare pins. simavr 1.6 has no phase-correct PWM (WGM 1), which the Arduino core
 *    uses for Timer1 (pins 9, 10) and Timer2 (pins 3, 11). Each pin's level is therefore computed
 *    from the registers the firmware wrote (DDR, PORT, TCCRnA/B, OCRnx) by the datasheet's rules:
 *    fast PWM (duty (OCR+1)/256, OCR latched at BOTTOM) and phase-correct PWM (duty OCR/255, OCR
 *    latched at TOP), non-inverting or inverting. Timer0's fast PWM is also emulated by simavr
 *    itself, and its raw pin waveform is kept (bench_raw_duty) to cross-check this model.
 *
 * Not modelled: the TWI as master (the firmware never is one), general-call addresses, TCNT writes
 * (the PWM phase runs from the timer's clock start), and the 9/10-bit and ICR- or OCR-topped PWM
 * modes (a pin in an unmodelled mode reads as an error, not as a level).
 *
 * Times are in CPU cycles since power-on (16 per microsecond); simavr keeps counting across resets.
 */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "avr_ioport.h"
#include "avr_twi.h"
#include "sim_avr.h"
#include "sim_elf.h"
#include "sim_hex.h"
#include "sim_interrupts.h"
#include "sim_io.h"
#include "sim_irq.h"
#include "sim_regbit.h"

#define F_CPU 16000000u
#define NPINS 20 /* Arduino D0..D13, A0..A5 (D14..D19) */

/* Data-space addresses of the ATmega328P registers the bench watches (datasheet register summary). */
enum {
    R_DDRB = 0x24, R_PORTB = 0x25, R_DDRC = 0x27, R_PORTC = 0x28,
    R_DDRD = 0x2A, R_PORTD = 0x2B, R_TCCR0A = 0x44, R_TCCR0B = 0x45, R_OCR0A = 0x47, R_OCR0B = 0x48,
    R_TCCR1A = 0x80, R_TCCR1B = 0x81, R_OCR1AL = 0x88, R_OCR1AH = 0x89, R_OCR1BL = 0x8A, R_OCR1BH = 0x8B,
    R_TCCR2A = 0xB0, R_TCCR2B = 0xB1, R_OCR2A = 0xB3, R_OCR2B = 0xB4,
};
static const uint16_t WATCHED[] = {R_DDRB, R_PORTB, R_DDRC, R_PORTC, R_DDRD, R_PORTD, R_TCCR0A, R_TCCR0B,
                                   R_OCR0A, R_OCR0B, R_TCCR1A, R_TCCR1B, R_OCR1AL, R_OCR1AH, R_OCR1BL,
                                   R_OCR1BH, R_TCCR2A, R_TCCR2B, R_OCR2A, R_OCR2B};

#define TWINT 0x80
#define TWEA 0x40
#define TWSTO 0x10
#define TWEN 0x04

/* Pin output kinds (bench_pin_segments). */
enum { K_INPUT = 0, K_DIGITAL = 1, K_PWM_FAST = 2, K_PWM_PHASE = 3, K_UNSUPPORTED = 4 };
/* Results of the I2C transfers. */
enum { I2C_OK = 0, I2C_NACK_ADDRESS = 1, I2C_NACK_DATA = 2, I2C_TIMEOUT = 3, I2C_CPU_STOPPED = 4 };

typedef struct {
    uint64_t cycle;      /* from this cycle on */
    uint8_t kind;        /* K_* */
    uint8_t level;       /* K_DIGITAL: the level; K_INPUT: the pull-up; K_PWM_*: 1 if inverting */
    int8_t chan;         /* output-compare channel 0..5 (0A, 0B, 1A, 1B, 2A, 2B) for PWM */
    uint32_t prescale;   /* timer clock divider, PWM only */
    uint64_t t_start;    /* cycle the timer's clock was started, PWM only */
} seg_t;

typedef struct { uint64_t cycle; uint16_t value; } ocr_t;   /* an OCR value in effect from cycle on */
typedef struct { uint64_t cycle; uint8_t level; } edge_t;

typedef struct { void *items; size_t n, cap, size; } vec_t;

static int vec_push(vec_t *v, const void *item) {
    if (v->n == v->cap) {
        size_t cap = v->cap ? 2 * v->cap : 64;
        void *p = realloc(v->items, cap * v->size);
        if (!p) return -1;
        v->items = p;
        v->cap = cap;
    }
    memcpy((char *)v->items + v->n * v->size, item, v->size);
    v->n++;
    return 0;
}
#define VEC_AT(v, type, i) (((type *)(v).items)[i])

typedef struct bench_t {
    avr_t *avr;
    avr_twi_t *twi;
    uint32_t bit_cycles;    /* one SCL period */
    uint64_t stretch_limit; /* longest clock stretch before a transfer fails, cycles */
    uint8_t regs[256];      /* last seen values of WATCHED */
    uint64_t timer_start[3];
    int addressed;          /* TWI slave state: 0 idle, 1 receiver, 2 transmitter */
    vec_t segs[NPINS];
    vec_t ocr[6];
    vec_t raw[NPINS];
    struct raw_param { struct bench_t *b; int pin; } raw_param[NPINS];
    uint64_t last_start, last_stop;
    uint32_t resets, stretches_max;
    int oom;
} bench_t;

/* ------------------------------------------------------------------ log */
static char log_buf[4096];
static size_t log_len;

static void logger(avr_t *avr, const int level, const char *format, va_list ap) {
    if (avr && level > avr->log) return;
    if (log_len < sizeof(log_buf) - 1) {
        int n = vsnprintf(log_buf + log_len, sizeof(log_buf) - log_len, format, ap);
        if (n > 0) log_len += (size_t)n;
        if (log_len > sizeof(log_buf) - 1) log_len = sizeof(log_buf) - 1;
    }
}

/* Copies (and clears) simavr's messages since the last call. */
int bench_log(char *out, int size) {
    int n = (int)log_len < size - 1 ? (int)log_len : size - 1;
    if (n < 0) return 0;
    memcpy(out, log_buf, (size_t)n);
    out[n] = 0;
    log_len = 0;
    return n;
}

/* ------------------------------------------------------------------ time */
static uint64_t now(bench_t *b) { return b->avr->cycle; }  /* simavr 1.6 keeps counting across resets */

uint64_t bench_cycle(bench_t *b) { return now(b); }
uint32_t bench_frequency(bench_t *b) { return b->avr->frequency; }

/* ------------------------------------------------------------------ pin model */
static const struct { uint16_t ddr, port; uint8_t bit; int8_t chan; } PINS[NPINS] = {
    {R_DDRD, R_PORTD, 0, -1}, {R_DDRD, R_PORTD, 1, -1}, {R_DDRD, R_PORTD, 2, -1}, {R_DDRD, R_PORTD, 3, 5},
    {R_DDRD, R_PORTD, 4, -1}, {R_DDRD, R_PORTD, 5, 1},  {R_DDRD, R_PORTD, 6, 0},  {R_DDRD, R_PORTD, 7, -1},
    {R_DDRB, R_PORTB, 0, -1}, {R_DDRB, R_PORTB, 1, 2},  {R_DDRB, R_PORTB, 2, 3},  {R_DDRB, R_PORTB, 3, 4},
    {R_DDRB, R_PORTB, 4, -1}, {R_DDRB, R_PORTB, 5, -1}, {R_DDRC, R_PORTC, 0, -1}, {R_DDRC, R_PORTC, 1, -1},
    {R_DDRC, R_PORTC, 2, -1}, {R_DDRC, R_PORTC, 3, -1}, {R_DDRC, R_PORTC, 4, -1}, {R_DDRC, R_PORTC, 5, -1},
};
static const uint16_t TCCRA[3] = {R_TCCR0A, R_TCCR1A, R_TCCR2A}, TCCRB[3] = {R_TCCR0B, R_TCCR1B, R_TCCR2B};

enum { M_OTHER = 0, M_NORMAL, M_FAST8, M_PHASE8 };

static int timer_mode(const uint8_t *r, int t) {
    int wgm = r[TCCRA[t]] & 3;
    if (t == 1) wgm |= (r[R_TCCR1B] >> 1) & 0x0C;  /* WGM13:12 */
    else wgm |= (r[TCCRB[t]] >> 1) & 0x04;         /* WGMn2 */
    if (wgm == 1) return M_PHASE8;
    if ((t == 1 && wgm == 5) || (t != 1 && wgm == 3)) return M_FAST8;
    if (wgm == 0) return M_NORMAL;
    return M_OTHER;
}

static uint32_t timer_prescale(const uint8_t *r, int t) {
    static const uint32_t div01[8] = {0, 1, 8, 64, 256, 1024, 0, 0};  /* 6, 7: external clock */
    static const uint32_t div2[8] = {0, 1, 8, 32, 64, 128, 256, 1024};
    int cs = r[TCCRB[t]] & 7;
    return t == 2 ? div2[cs] : div01[cs];
}

static uint16_t ocr_register(const uint8_t *r, int chan) {
    switch (chan) {
    case 0: return r[R_OCR0A];
    case 1: return r[R_OCR0B];
    case 2: return (uint16_t)(r[R_OCR1AL] | (r[R_OCR1AH] << 8));
    case 3: return (uint16_t)(r[R_OCR1BL] | (r[R_OCR1BH] << 8));
    case 4: return r[R_OCR2A];
    default: return r[R_OCR2B];
    }
}

static seg_t describe(bench_t *b, int pin) {
    const uint8_t *r = b->regs;
    seg_t s = {0};
    s.chan = -1;
    uint8_t mask = (uint8_t)(1u << PINS[pin].bit);
    uint8_t level = (r[PINS[pin].port] & mask) ? 1 : 0;
    if (!(r[PINS[pin].ddr] & mask)) {
        s.kind = K_INPUT;
        s.level = level;
        return s;
    }
    int chan = PINS[pin].chan;
    if (chan >= 0) {
        int t = chan / 2;
        int com = (r[TCCRA[t]] >> ((chan % 2) ? 4 : 6)) & 3;
        int mode = timer_mode(r, t);
        uint32_t prescale = timer_prescale(r, t);
        /* COM 1 in the fixed-TOP PWM modes is "normal port operation", as COM 0. */
        if (com >= 2 && (mode == M_FAST8 || mode == M_PHASE8) && prescale) {
            s.kind = mode == M_FAST8 ? K_PWM_FAST : K_PWM_PHASE;
            s.level = com == 3;
            s.chan = (int8_t)chan;
            s.prescale = prescale;
            s.t_start = b->timer_start[t];
            return s;
        }
        if (com != 0 && !(com == 1 && (mode == M_FAST8 || mode == M_PHASE8))) {
            s.kind = K_UNSUPPORTED;  /* compare output in a mode the model does not cover */
            s.chan = (int8_t)chan;
            return s;
        }
    }
    s.kind = K_DIGITAL;
    s.level = level;
    return s;
}

static int same_seg(const seg_t *a, const seg_t *c) {
    return a->kind == c->kind && a->level == c->level && a->chan == c->chan && a->prescale == c->prescale &&
           a->t_start == c->t_start;
}

/* The first cycle after `cycle` at which a PWM timer latches a new OCR value. */
static uint64_t next_latch(uint64_t cycle, int mode, uint64_t t_start, uint32_t prescale) {
    uint64_t off = cycle > t_start ? cycle - t_start : 0;
    if (mode == M_FAST8) {  /* at BOTTOM */
        uint64_t period = 256ull * prescale;
        return t_start + (off / period + 1) * period;
    }
    uint64_t top = 255ull * prescale, period = 510ull * prescale;  /* phase correct: at TOP */
    if (off < top) return t_start + top;
    return t_start + top + ((off - top) / period + 1) * period;
}

static void record_ocr(bench_t *b, int chan, uint64_t t) {
    int timer = chan / 2;
    int mode = timer_mode(b->regs, timer);
    uint32_t prescale = timer_prescale(b->regs, timer);
    uint64_t when = t;
    if ((mode == M_FAST8 || mode == M_PHASE8) && prescale)  /* double-buffered in the PWM modes */
        when = next_latch(t, mode, b->timer_start[timer], prescale);
    vec_t *v = &b->ocr[chan];
    while (v->n && VEC_AT(*v, ocr_t, v->n - 1).cycle > when) v->n--;  /* superseded before it latched */
    if (v->n && VEC_AT(*v, ocr_t, v->n - 1).cycle == when) v->n--;
    ocr_t o = {when, ocr_register(b->regs, chan)};
    if (vec_push(v, &o)) b->oom = 1;
}

static void refresh(bench_t *b) {
    avr_t *avr = b->avr;
    uint64_t t = now(b);
    uint8_t old[256];
    memcpy(old, b->regs, sizeof old);
    int changed = 0;
    for (size_t i = 0; i < sizeof WATCHED / sizeof WATCHED[0]; ++i) {
        uint16_t a = WATCHED[i];
        if (b->regs[a] != avr->data[a]) {
            b->regs[a] = avr->data[a];
            changed = 1;
        }
    }
    if (!changed) return;
    for (int timer = 0; timer < 3; ++timer) {
        if (timer_prescale(old, timer) != timer_prescale(b->regs, timer)) b->timer_start[timer] = t;
    }
    for (int chan = 0; chan < 6; ++chan) {
        if (ocr_register(old, chan) != ocr_register(b->regs, chan)) record_ocr(b, chan, t);
    }
    for (int pin = 0; pin < NPINS; ++pin) {
        seg_t s = describe(b, pin);
        vec_t *v = &b->segs[pin];
        if (v->n && same_seg(&VEC_AT(*v, seg_t, v->n - 1), &s)) continue;
        s.cycle = t;
        if (vec_push(v, &s)) b->oom = 1;
    }
}

static void on_register(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq;
    (void)value;
    refresh((bench_t *)param);
}


static void on_raw_pin(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq;
    struct raw_param *p = (struct raw_param *)param;
    bench_t *b = p->b;
    vec_t *v = &b->raw[p->pin];
    uint8_t level = (value & 0xFF) ? 1 : 0;
    if (v->n && VEC_AT(*v, edge_t, v->n - 1).level == level) return;
    edge_t e = {now(b), level};
    if (vec_push(v, &e)) b->oom = 1;
}

/* ------------------------------------------------------------------ the TWI slave */
static void twsr_set(bench_t *b, uint8_t status) {
    uint8_t *r = &b->avr->data[b->twi->r_twsr];
    *r = (uint8_t)((status & 0xF8) | (*r & 0x07));
}

/* The hardware finished a bus event: status in TWSR, TWINT set (the interrupt if TWIE). */
static void twi_event(bench_t *b, uint8_t status) {
    twsr_set(b, status);
    avr_raise_interrupt(b->avr, &b->twi->twi);
}

/* TWCR as the hardware treats it: TWINT is cleared by writing a one, which releases SCL; TWSTO
 * in slave mode only recovers from a bus error and clears itself. */
static void twcr_write(avr_t *avr, avr_io_addr_t addr, uint8_t v, void *param) {
    bench_t *b = (bench_t *)param;
    uint8_t old = avr->data[addr];
    uint8_t twint = (old & TWINT) && !(v & TWINT);
    avr->data[addr] = (uint8_t)((v & ~(TWINT | TWSTO)) | (twint ? TWINT : 0));
    if ((old & TWINT) && !twint) {
        avr_clear_interrupt(avr, &b->twi->twi);
        twsr_set(b, 0xF8);
    }
    if (!(v & TWEN)) {
        b->addressed = 0;
        avr->data[addr] &= (uint8_t)~TWINT;
        avr_clear_interrupt(avr, &b->twi->twi);
        twsr_set(b, 0xF8);
    }
}

static int step(bench_t *b) {
    int state = avr_run(b->avr);
    return (state == cpu_Done || state == cpu_Crashed) ? I2C_CPU_STOPPED : I2C_OK;
}

static int run_for(bench_t *b, uint64_t cycles) {
    uint64_t end = now(b) + cycles;
    while (now(b) < end) {
        if (step(b)) return I2C_CPU_STOPPED;
    }
    return I2C_OK;
}

/* Clock stretching: the slave holds SCL low while TWINT is set. */
static int stretch(bench_t *b) {
    uint64_t start = now(b);
    const uint8_t *twcr = &b->avr->data[b->twi->r_twcr];
    while (*twcr & TWINT) {
        if (now(b) - start > b->stretch_limit) return I2C_TIMEOUT;
        if (step(b)) return I2C_CPU_STOPPED;
    }
    uint64_t held = now(b) - start;
    if (held > b->stretches_max) b->stretches_max = (uint32_t)held;
    return I2C_OK;
}

static int address_match(bench_t *b, uint8_t address) {
    const uint8_t *d = b->avr->data;
    uint8_t twcr = d[b->twi->r_twcr];
    if (!(twcr & TWEN) || !(twcr & TWEA)) return 0;
    uint8_t own = (uint8_t)(d[b->twi->r_twar] >> 1), mask = (uint8_t)(d[b->twi->r_twamr] >> 1);
    return ((address ^ own) & ~mask & 0x7F) == 0;
}

static int finish(bench_t *b, int rc) {
    if (rc == I2C_OK || rc == I2C_NACK_ADDRESS || rc == I2C_NACK_DATA) {
        int stop = run_for(b, b->bit_cycles);  /* STOP condition */
        if (stop) rc = stop;
    }
    b->last_stop = now(b);
    return rc;
}

/* An I2C write of len bytes to the 7-bit address: START, SLA+W, the bytes, STOP. Returns I2C_*;
 * *acked is the number of data bytes the slave acknowledged. */
int bench_i2c_write(bench_t *b, uint8_t address, const uint8_t *data, int len, int *acked) {
    *acked = 0;
    int rc = stretch(b);
    if (rc) return rc;
    b->last_start = now(b);
    if ((rc = run_for(b, 10ull * b->bit_cycles))) return finish(b, rc);  /* START, address, ACK bit */
    if (!address_match(b, address)) return finish(b, I2C_NACK_ADDRESS);
    b->addressed = 1;
    twi_event(b, 0x60);
    if ((rc = stretch(b))) return finish(b, rc);
    for (int i = 0; i < len; ++i) {
        if ((rc = run_for(b, 9ull * b->bit_cycles))) return finish(b, rc);
        int ack = (b->avr->data[b->twi->r_twcr] & TWEA) != 0;
        b->avr->data[b->twi->r_twdr] = data[i];
        twi_event(b, ack ? 0x80 : 0x88);
        if ((rc = stretch(b))) return finish(b, rc);
        if (!ack) {  /* after a NACK the slave is no longer addressed: no 0xA0 */
            b->addressed = 0;
            return finish(b, I2C_NACK_DATA);
        }
        (*acked)++;
    }
    rc = finish(b, I2C_OK);
    if (rc == I2C_OK) {
        twi_event(b, 0xA0);
        b->addressed = 0;
    }
    return rc;
}

/* An I2C read of len bytes: START, SLA+R, the bytes (ACK on all but the last, NACK on the last),
 * STOP. Bytes after the slave has stopped transmitting read as 0xFF. *count: bytes read. */
int bench_i2c_read(bench_t *b, uint8_t address, uint8_t *out, int len, int *count) {
    *count = 0;
    int rc = stretch(b);
    if (rc) return rc;
    b->last_start = now(b);
    if ((rc = run_for(b, 10ull * b->bit_cycles))) return finish(b, rc);
    if (!address_match(b, address)) return finish(b, I2C_NACK_ADDRESS);
    b->addressed = 2;
    twi_event(b, 0xA8);
    if ((rc = stretch(b))) return finish(b, rc);
    for (int i = 0; i < len; ++i) {
        const uint8_t *d = b->avr->data;
        uint8_t byte = b->addressed == 2 ? d[b->twi->r_twdr] : 0xFF;
        int more = (d[b->twi->r_twcr] & TWEA) != 0;
        if ((rc = run_for(b, 9ull * b->bit_cycles))) return finish(b, rc);
        out[i] = byte;
        (*count)++;
        if (b->addressed == 2) {
            uint8_t status = i == len - 1 ? 0xC0 : (more ? 0xB8 : 0xC8);
            twi_event(b, status);
            if (status != 0xB8) b->addressed = 0;
            if ((rc = stretch(b))) return finish(b, rc);
        }
    }
    return finish(b, I2C_OK);
}

uint64_t bench_last_start(bench_t *b) { return b->last_start; }
uint64_t bench_last_stop(bench_t *b) { return b->last_stop; }
uint32_t bench_stretch_max(bench_t *b) { return b->stretches_max; }

/* The slave answers its address: TWI on, acknowledging, address set. */
int bench_twi_ready(bench_t *b) {
    const uint8_t *d = b->avr->data;
    return (d[b->twi->r_twcr] & (TWEN | TWEA)) == (TWEN | TWEA) && d[b->twi->r_twar] != 0;
}

uint8_t bench_twi_address(bench_t *b) { return (uint8_t)(b->avr->data[b->twi->r_twar] >> 1); }

/* Runs the CPU up to cycle; I2C_CPU_STOPPED if the program stopped, -1 if recording ran out of memory. */
int bench_run_until(bench_t *b, uint64_t cycle) {
    while (now(b) < cycle) {
        if (step(b)) return I2C_CPU_STOPPED;
    }
    return b->oom ? -1 : I2C_OK;
}

/* ------------------------------------------------------------------ queries */
static const seg_t *seg_at(const bench_t *b, int pin, uint64_t cycle, size_t *index) {
    const vec_t *v = &b->segs[pin];
    size_t lo = 0, hi = v->n;  /* the last segment starting at or before cycle */
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (VEC_AT(*v, seg_t, mid).cycle <= cycle) lo = mid;
        else hi = mid;
    }
    if (index) *index = lo;
    return v->n ? &VEC_AT(*v, seg_t, lo) : NULL;
}

static size_t ocr_index(const bench_t *b, int chan, uint64_t cycle) {
    const vec_t *v = &b->ocr[chan];
    size_t lo = 0, hi = v->n;  /* number of entries in effect at cycle */
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (VEC_AT(*v, ocr_t, mid).cycle <= cycle) lo = mid + 1;
        else hi = mid;
    }
    return lo;
}

static uint16_t ocr_at(const bench_t *b, int chan, uint64_t cycle) {
    size_t n = ocr_index(b, chan, cycle);
    return n ? VEC_AT(b->ocr[chan], ocr_t, n - 1).value : 0;  /* OCR registers reset to 0 */
}

static int pwm_level(const seg_t *s, uint16_t ocr, uint64_t cycle) {
    uint64_t tick = (cycle - s->t_start) / s->prescale;
    int high;
    if (s->kind == K_PWM_FAST) {
        high = (tick % 256) <= ocr;  /* set at BOTTOM, cleared on the match: (OCR+1)/256 */
    } else if (ocr == 0 || ocr >= 255) {
        high = ocr != 0;  /* BOTTOM: constantly low; TOP: constantly high */
    } else {
        uint64_t pos = tick % 510;  /* up 0..255, down 254..1 */
        high = pos <= 255 ? pos < ocr : (510 - pos) <= ocr;
    }
    return s->level ? !high : high;
}

static int level_of(const bench_t *b, const seg_t *s, uint64_t cycle) {
    switch (s->kind) {
    case K_DIGITAL: return s->level;
    case K_INPUT: return -1;
    case K_PWM_FAST:
    case K_PWM_PHASE: return pwm_level(s, ocr_at(b, s->chan, cycle), cycle);
    default: return -2;
    }
}

/* The pin's output at cycle: 0 or 1, -1 while it is an input, -2 in an unmodelled timer mode. */
int bench_pin_level(bench_t *b, int pin, uint64_t cycle) {
    if (pin < 0 || pin >= NPINS) return -3;
    const seg_t *s = seg_at(b, pin, cycle, NULL);
    return s ? level_of(b, s, cycle) : -1;
}

/* PWM period at cycle in cycles, 0 when the pin is not a PWM output then. */
uint64_t bench_pin_period(bench_t *b, int pin, uint64_t cycle) {
    if (pin < 0 || pin >= NPINS) return 0;
    const seg_t *s = seg_at(b, pin, cycle, NULL);
    if (!s || (s->kind != K_PWM_FAST && s->kind != K_PWM_PHASE)) return 0;
    return (s->kind == K_PWM_FAST ? 256ull : 510ull) * s->prescale;
}

/* Fraction of [c0, c1) the pin is high (an input counts as low); -1 for a bad pin or window,
 * -2 if the pin was in an unmodelled timer mode. */
double bench_pin_duty(bench_t *b, int pin, uint64_t c0, uint64_t c1) {
    if (pin < 0 || pin >= NPINS || c1 <= c0) return -1;
    size_t i;
    if (!seg_at(b, pin, c0, &i)) return 0;
    const vec_t *v = &b->segs[pin];
    double high = 0;
    for (; i < v->n && VEC_AT(*v, seg_t, i).cycle < c1; ++i) {
        const seg_t *s = &VEC_AT(*v, seg_t, i);
        uint64_t a = s->cycle > c0 ? s->cycle : c0;
        uint64_t e = (i + 1 < v->n && VEC_AT(*v, seg_t, i + 1).cycle < c1) ? VEC_AT(*v, seg_t, i + 1).cycle : c1;
        if (s->kind == K_UNSUPPORTED) return -2;
        if (s->kind == K_DIGITAL && s->level) high += (double)(e - a);
        if (s->kind != K_PWM_FAST && s->kind != K_PWM_PHASE) continue;
        for (uint64_t c = a; c < e;) {  /* one timer tick at a time: the level is constant within one */
            uint64_t tick = (c - s->t_start) / s->prescale;
            uint64_t next = s->t_start + (tick + 1) * s->prescale;
            if (next > e) next = e;
            if (pwm_level(s, ocr_at(b, s->chan, c), c)) high += (double)(next - c);
            c = next;
        }
    }
    return high / (double)(c1 - c0);
}

/* The same from the pin waveform simavr itself produces (PORT writes and its own timers). */
double bench_raw_duty(bench_t *b, int pin, uint64_t c0, uint64_t c1) {
    if (pin < 0 || pin >= NPINS || c1 <= c0) return -1;
    const vec_t *v = &b->raw[pin];
    double high = 0;
    uint8_t level = 0;
    uint64_t c = c0;
    for (size_t i = 0; i < v->n; ++i) {
        const edge_t *e = &VEC_AT(*v, edge_t, i);
        if (e->cycle <= c0) {
            level = e->level;
            continue;
        }
        if (e->cycle >= c1) break;
        if (level) high += (double)(e->cycle - c);
        c = e->cycle;
        level = e->level;
    }
    if (level) high += (double)(c1 - c);
    return high / (double)(c1 - c0);
}

/* Copies the pin's output segments (from cycle on: kind K_*, level, OCR channel); returns their
 * total number, which may exceed max. */
int bench_pin_segments(bench_t *b, int pin, uint64_t *cycle, uint8_t *kind, uint8_t *level, int8_t *chan, int max) {
    if (pin < 0 || pin >= NPINS) return -1;
    const vec_t *v = &b->segs[pin];
    for (size_t i = 0; i < v->n && (int)i < max; ++i) {
        const seg_t *s = &VEC_AT(*v, seg_t, i);
        cycle[i] = s->cycle;
        kind[i] = s->kind;
        level[i] = s->level;
        chan[i] = s->chan;
    }
    return (int)v->n;
}

/* Copies the OCR values of a compare channel (0A, 0B, 1A, 1B, 2A, 2B) with the cycle each took
 * effect (the double buffer latches it at BOTTOM or TOP); returns their total number. */
int bench_ocr_history(bench_t *b, int chan, uint64_t *cycle, uint16_t *value, int max) {
    if (chan < 0 || chan >= 6) return -1;
    const vec_t *v = &b->ocr[chan];
    for (size_t i = 0; i < v->n && (int)i < max; ++i) {
        cycle[i] = VEC_AT(*v, ocr_t, i).cycle;
        value[i] = VEC_AT(*v, ocr_t, i).value;
    }
    return (int)v->n;
}

uint32_t bench_resets(bench_t *b) { return b->resets; }

uint8_t bench_peek(bench_t *b, uint16_t address) {
    return address <= b->avr->ramend ? b->avr->data[address] : 0;
}

/* ------------------------------------------------------------------ open and close */
#define MAX_BENCHES 64
static bench_t *benches[MAX_BENCHES];
static void (*core_reset)(avr_t *avr);

static void on_reset(avr_t *avr) {
    if (core_reset) core_reset(avr);
    for (int i = 0; i < MAX_BENCHES; ++i) {
        bench_t *b = benches[i];
        if (b && b->avr == avr) {
            b->resets++;
            b->addressed = 0;
            refresh(b);  /* the I/O registers are zero again: every pin an input */
        }
    }
}

static void no_sleep(avr_t *avr, avr_cycle_count_t how_long) {
    (void)avr;
    (void)how_long;  /* simavr's raw mode would sleep in wall-clock time */
}

static void fail(char *err, int size, const char *message, const char *detail) {
    if (err && size > 0) snprintf(err, (size_t)size, "%s%s%s", message, detail ? ": " : "", detail ? detail : "");
}

void bench_close(bench_t *b) {
    if (!b) return;
    for (int i = 0; i < MAX_BENCHES; ++i) {
        if (benches[i] == b) benches[i] = NULL;
    }
    if (b->avr) {
        avr_terminate(b->avr);
        free(b->avr);
    }
    for (int p = 0; p < NPINS; ++p) {
        free(b->segs[p].items);
        free(b->raw[p].items);
    }
    for (int c = 0; c < 6; ++c) free(b->ocr[c].items);
    free(b);
}

/* The program image of an Intel HEX file, or of an ELF file's .text and .data (path ending .elf). */
static uint8_t *read_image(const char *path, uint32_t *size, uint32_t *start) {
    size_t n = strlen(path);
    if (n < 4 || strcmp(path + n - 4, ".elf") != 0) return read_ihex_file(path, size, start);
    /* The struct's tail depends on how libsimavr was built (ELF_SYMBOLS): leave it room. */
    elf_firmware_t *elf = calloc(1, sizeof(elf_firmware_t) + 1024);
    uint8_t *image = NULL;
    if (elf && elf_read_firmware(path, elf) == 0 && elf->flash && elf->flashsize) {
        image = elf->flash;
        *size = elf->flashsize;
        *start = elf->flashbase;
    } else if (elf) {
        free(elf->flash);
    }
    if (elf) free(elf->eeprom);
    free(elf);
    return image;
}

/* Loads a program (Intel HEX, or ELF) into an ATmega328P at 16 MHz, held in reset until the first
 * run. i2c_hz: SCL frequency of the emulated master; stretch_ms: longest clock stretch it accepts. */
bench_t *bench_open(const char *path, uint32_t i2c_hz, double stretch_ms, char *err, int err_size) {
    avr_global_logger_set(logger);
    if (!i2c_hz || i2c_hz > F_CPU / 16) {
        fail(err, err_size, "I2C clock must be within 1 Hz .. 1 MHz", NULL);
        return NULL;
    }
    uint32_t size = 0, start = 0;
    uint8_t *image = read_image(path, &size, &start);
    if (!image || !size) {
        free(image);
        fail(err, err_size, "cannot read the program (Intel HEX, or ELF)", path);
        return NULL;
    }
    bench_t *b = calloc(1, sizeof *b);
    avr_t *avr = b ? avr_make_mcu_by_name("atmega328p") : NULL;
    if (!avr) {
        free(image);
        free(b);
        fail(err, err_size, "simavr has no atmega328p core", NULL);
        return NULL;
    }
    b->avr = avr;
    avr_init(avr);
    avr->frequency = F_CPU;
    avr->log = LOG_WARNING;
    avr->sleep = no_sleep;
    if ((uint64_t)start + size > (uint64_t)avr->flashend + 1) {
        free(image);
        bench_close(b);
        fail(err, err_size, "the program does not fit the ATmega328P's 32 KiB flash", path);
        return NULL;
    }
    avr_loadcode(avr, image, size, start);
    free(image);
    for (int p = 0; p < NPINS; ++p) {
        b->segs[p].size = sizeof(seg_t);
        b->raw[p].size = sizeof(edge_t);
    }
    for (int c = 0; c < 6; ++c) b->ocr[c].size = sizeof(ocr_t);
    for (avr_io_t *io = avr->io_port; io; io = io->next) {
        if (io->kind && !strcmp(io->kind, "twi")) b->twi = (avr_twi_t *)io;
    }
    avr_io_addr_t twcr = b->twi ? AVR_DATA_TO_IO(b->twi->r_twcr) : 0;
    if (!b->twi || avr->io[twcr].w.param != b->twi) {
        bench_close(b);
        fail(err, err_size, "unexpected simavr TWI layout (not simavr 1.6?)", NULL);
        return NULL;
    }
    avr->io[twcr].w.c = twcr_write;
    avr->io[twcr].w.param = b;
    b->bit_cycles = F_CPU / i2c_hz;
    b->stretch_limit = (uint64_t)(stretch_ms * F_CPU / 1000.0);
    int slot = -1;
    for (int i = 0; i < MAX_BENCHES && slot < 0; ++i) {
        if (!benches[i]) slot = i;
    }
    if (slot < 0) {
        bench_close(b);
        fail(err, err_size, "too many emulated boards open", NULL);
        return NULL;
    }
    benches[slot] = b;
    if (!core_reset && avr->reset != on_reset) core_reset = avr->reset;
    avr->reset = on_reset;
    memcpy(b->regs, avr->data, sizeof b->regs < (size_t)avr->ramend + 1 ? sizeof b->regs : (size_t)avr->ramend + 1);
    for (int p = 0; p < NPINS; ++p) {
        seg_t s = describe(b, p);
        s.cycle = now(b);
        vec_push(&b->segs[p], &s);
    }
    for (size_t i = 0; i < sizeof WATCHED / sizeof WATCHED[0]; ++i)
        avr_irq_register_notify(avr_iomem_getirq(avr, WATCHED[i], NULL, AVR_IOMEM_IRQ_ALL), on_register, b);
    for (int p = 0; p < NPINS; ++p) {
        char port = PINS[p].port == R_PORTB ? 'B' : PINS[p].port == R_PORTC ? 'C' : 'D';
        b->raw_param[p].b = b;
        b->raw_param[p].pin = p;
        avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ(port), PINS[p].bit), on_raw_pin,
                                &b->raw_param[p]);
    }
    return b;
}
