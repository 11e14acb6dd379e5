/*
 * motor_node.ino - one side of the sacnav robot: an Arduino Nano (ATmega328P) as an I2C slave
 * that drives that side's two DC motors through an L298N.
 *
 * The Jetson writes a 7-byte command (two signed PWM values, a sequence number and a CRC; see
 * motor_packet.h) about ten times a second. The I2C receive handler only copies the bytes; the
 * loop checks them, applies them to the L298N and stops the motors when no valid command has
 * arrived for MOTOR_WATCHDOG_MS (250 ms). A read returns a 6-byte status.
 *
 * Flash the same sketch to both boards, the left one with MOTOR_NODE_SIDE 0 and the right one
 * with MOTOR_NODE_SIDE 1 (edit the line below, or pass -DMOTOR_NODE_SIDE=1; see hardware/README.md).
 */
#include <Arduino.h>
#include <Wire.h>

#include "motor_packet.h"

/* ------------------------------------------------------------------ configuration */
#ifndef MOTOR_NODE_SIDE
#define MOTOR_NODE_SIDE 0  /* 0: left side, 1: right side */
#endif

/* 7-bit I2C address. The thesis puts the two boards on separate Jetson buses (left on bus 8,
 * header pins 3/5; right on bus 1, pins 27/28), so the addresses need not differ; they do by
 * default so that both boards can also share one bus. */
#ifndef MOTOR_NODE_ADDRESS
#if MOTOR_NODE_SIDE == 0
#define MOTOR_NODE_ADDRESS 0x08
#else
#define MOTOR_NODE_ADDRESS 0x09
#endif
#endif

/* L298N pins. Channel A uses the thesis's pins (left Nano 10, 11, 12; right Nano 9, 6, 7), the
 * enable on the PWM-capable pin. The thesis names only three pins per board; channel B, for the
 * second motor of the side, uses pins 5 (enable, PWM), 4 and 8 on both boards. */
#if MOTOR_NODE_SIDE == 0
#define PIN_EN_A 10
#define PIN_IN1 11
#define PIN_IN2 12
#else
#define PIN_EN_A 9
#define PIN_IN1 6
#define PIN_IN2 7
#endif
#define PIN_EN_B 5
#define PIN_IN3 4
#define PIN_IN4 8

/* 2: motor A (front) on channel A, motor B (rear) on channel B. 1: both motors of the side on
 * channel A (wired in parallel, as three pins per board suggest); the command's motor A value is
 * used and channel B is left off. */
#ifndef MOTOR_CHANNELS
#define MOTOR_CHANNELS 2
#endif

/* Flip a motor whose wires are swapped, so that positive PWM always drives the robot forward. */
#ifndef MOTOR_INVERT_A
#define MOTOR_INVERT_A 0
#endif
#ifndef MOTOR_INVERT_B
#define MOTOR_INVERT_B 0
#endif

/* Largest |PWM| this board ever applies, counts (<= MOTOR_PWM_MAX). The Jetson never sends more
 * than its calibrated limit; this is the last line of defence. */
#ifndef MOTOR_PWM_LIMIT
#define MOTOR_PWM_LIMIT MOTOR_PWM_MAX
#endif

/* Stop by braking (L298N enable high, both inputs low: the motor terminals are shorted), or 0 to
 * let the motors coast (enable low). */
#ifndef MOTOR_BRAKE
#define MOTOR_BRAKE 1
#endif

/* The Jetson's I2C runs at 3.3 V. Wire.begin() enables the ATmega's internal pull-ups to 5 V;
 * with MOTOR_I2C_PULLUPS 0 they are switched off again and the bus relies on the Jetson's
 * pull-ups (or a level shifter's). */
#ifndef MOTOR_I2C_PULLUPS
#define MOTOR_I2C_PULLUPS 0
#endif

/* Reset the board if the loop hangs for 500 ms (AVR watchdog). Needs a bootloader that handles
 * watchdog resets (Optiboot, the "ATmega328P" Nano setting, not "Old Bootloader"). */
#ifndef MOTOR_HW_WATCHDOG
#define MOTOR_HW_WATCHDOG 0
#endif

#if MOTOR_HW_WATCHDOG
#include <avr/wdt.h>
#endif

#if MOTOR_PWM_LIMIT > MOTOR_PWM_MAX || MOTOR_PWM_LIMIT < 0
#error "MOTOR_PWM_LIMIT must be within 0..MOTOR_PWM_MAX"
#endif
#if MOTOR_CHANNELS != 1 && MOTOR_CHANNELS != 2
#error "MOTOR_CHANNELS must be 1 or 2"
#endif

/* ------------------------------------------------------------------ state */
static volatile uint8_t rx_buf[MOTOR_PACKET_SIZE];
static volatile uint8_t rx_len = 0;       /* bytes in the last write, even beyond rx_buf */
static volatile uint8_t rx_pending = 0;
static volatile uint8_t tx_buf[MOTOR_STATUS_SIZE];
static motor_link_t motor_link;
static int16_t applied[2] = {1, 1};       /* forces the first apply in setup() */

/* I2C write from the Jetson (interrupt context): copy the bytes, nothing else. */
static void on_receive(int count) {
    (void)count;
    uint8_t n = 0;
    while (Wire.available()) {
        int b = Wire.read();
        if (n < MOTOR_PACKET_SIZE) rx_buf[n] = (uint8_t)b;
        if (n < 255) n++;
    }
    rx_len = n;
    rx_pending = 1;
}

/* I2C read from the Jetson (interrupt context): send the status the loop prepared. */
static void on_request() {
    uint8_t out[MOTOR_STATUS_SIZE];
    for (uint8_t i = 0; i < MOTOR_STATUS_SIZE; ++i) out[i] = tx_buf[i];
    Wire.write(out, MOTOR_STATUS_SIZE);
}

/* Wire's buffer holds 32 bytes: twi.c acknowledges and drops the 33rd byte of a write and then
 * clears TWEA, so the 34th is refused (status 0x88), after which the TWI ignores its own address
 * until TWEA is set again: one oversized write would leave the board deaf until reset. TWEA is otherwise clear only while
 * the last byte of a status read goes out (one byte time, 90 us at 100 kHz), so clear for
 * MOTOR_I2C_REARM_US with no TWI interrupt pending means deaf, and the loop sets it again. */
#ifndef MOTOR_I2C_REARM_US
#define MOTOR_I2C_REARM_US 2000
#endif

static void rearm_i2c() {
    static uint8_t clear = 0;
    static uint32_t since = 0;
    if (TWCR & (_BV(TWEA) | _BV(TWINT))) {
        clear = 0;
        return;
    }
    const uint32_t now = micros();
    if (!clear) {
        clear = 1;
        since = now;
        return;
    }
    if (now - since < MOTOR_I2C_REARM_US) return;
    noInterrupts();
    if (!(TWCR & (_BV(TWEA) | _BV(TWINT)))) TWCR = _BV(TWEN) | _BV(TWIE) | _BV(TWEA);
    interrupts();
    clear = 0;
}

static void drive(uint8_t en, uint8_t in_a, uint8_t in_b, int16_t pwm) {
    if (pwm > MOTOR_PWM_LIMIT) pwm = MOTOR_PWM_LIMIT;
    if (pwm < -MOTOR_PWM_LIMIT) pwm = -MOTOR_PWM_LIMIT;
    if (pwm == 0) {
        digitalWrite(in_a, LOW);
        digitalWrite(in_b, LOW);
        analogWrite(en, MOTOR_BRAKE ? 255 : 0);
    } else if (pwm > 0) {
        digitalWrite(in_a, HIGH);
        digitalWrite(in_b, LOW);
        analogWrite(en, pwm);
    } else {
        digitalWrite(in_a, LOW);
        digitalWrite(in_b, HIGH);
        analogWrite(en, -pwm);
    }
}

static void apply(const int16_t pwm[2]) {
    if (pwm[0] == applied[0] && pwm[1] == applied[1]) return;
    drive(PIN_EN_A, PIN_IN1, PIN_IN2, MOTOR_INVERT_A ? -pwm[0] : pwm[0]);
#if MOTOR_CHANNELS == 2
    drive(PIN_EN_B, PIN_IN3, PIN_IN4, MOTOR_INVERT_B ? -pwm[1] : pwm[1]);
#endif
    applied[0] = pwm[0];
    applied[1] = pwm[1];
    digitalWrite(LED_BUILTIN, (pwm[0] != 0 || pwm[1] != 0) ? HIGH : LOW);
}

static void publish_status() {
    uint8_t out[MOTOR_STATUS_SIZE];
    motor_status_encode(&motor_link, out);
    noInterrupts();
    for (uint8_t i = 0; i < MOTOR_STATUS_SIZE; ++i) tx_buf[i] = out[i];
    interrupts();
}

void setup() {
    const uint8_t outputs[] = {PIN_EN_A, PIN_IN1, PIN_IN2, PIN_EN_B, PIN_IN3, PIN_IN4, LED_BUILTIN};
    for (uint8_t i = 0; i < sizeof(outputs); ++i) pinMode(outputs[i], OUTPUT);
    const int16_t stop[2] = {0, 0};
    apply(stop);  /* motors stopped before anything can command them */
#if MOTOR_CHANNELS == 1
    drive(PIN_EN_B, PIN_IN3, PIN_IN4, 0);
#endif
    motor_link_init(&motor_link);
    publish_status();
    Wire.begin(MOTOR_NODE_ADDRESS);
#if !MOTOR_I2C_PULLUPS
    digitalWrite(SDA, LOW);
    digitalWrite(SCL, LOW);
#endif
    Wire.onReceive(on_receive);
    Wire.onRequest(on_request);
#if MOTOR_HW_WATCHDOG
    wdt_enable(WDTO_500MS);
#endif
}

void loop() {
#if MOTOR_HW_WATCHDOG
    wdt_reset();
#endif
    if (rx_pending) {
        uint8_t buf[MOTOR_PACKET_SIZE];
        uint8_t len;
        noInterrupts();
        len = rx_len;
        for (uint8_t i = 0; i < MOTOR_PACKET_SIZE; ++i) buf[i] = rx_buf[i];
        rx_pending = 0;
        interrupts();
        motor_link_receive(&motor_link, buf, len, millis());
    }
    int16_t pwm[2];
    motor_link_output(&motor_link, millis(), pwm);
#if MOTOR_CHANNELS == 1
    pwm[1] = 0;
#endif
    apply(pwm);
    publish_status();
    rearm_i2c();
}
