/*
 * motor_packet.h - the motor command the Jetson sends to each Arduino Nano over I2C, its check,
 * and the watchdog that stops the motors when commands stop coming.
 *
 * Plain C99 with no Arduino dependency: motor_node.ino includes it, and the sacnav tests compile
 * it with the host's gcc and check it against the Python encoder (sacnav/robot/packet.py), so the
 * two ends of the wire are tested against each other. Keep the constants here and in packet.py
 * equal; tests/test_firmware_packet.py reads them from this file and fails if they drift.
 *
 * Command packet, MOTOR_PACKET_SIZE = 7 bytes, written by the master in one I2C transaction:
 *
 *   byte 0     MOTOR_PACKET_TYPE (0xA1)
 *   byte 1     sequence number, 0..255, incremented (mod 256) by the master for every packet
 *   byte 2, 3  PWM of motor A (front), int16, little-endian, -MOTOR_PWM_MAX..MOTOR_PWM_MAX counts;
 *              the sign is the direction (positive drives the robot forward)
 *   byte 4, 5  PWM of motor B (rear), the same
 *   byte 6     CRC-8 of bytes 0..5 (polynomial 0x07, initial value 0, no reflection: CRC-8/SMBUS)
 *
 * A packet is accepted when its length, type, CRC and PWM range are right and its sequence number
 * differs from the last accepted one (a repeated packet, e.g. a bus retry, does not count as a
 * fresh command and does not feed the watchdog, nor does it restart motors the watchdog stopped).
 * The motors run only while the last accepted packet is younger than MOTOR_WATCHDOG_MS; after that
 * they stop and stay stopped until the next accepted packet.
 *
 * Status packet, MOTOR_STATUS_SIZE = 6 bytes, returned on an I2C read:
 *
 *   byte 0  MOTOR_STATUS_TYPE (0xB1)
 *   byte 1  sequence number of the last accepted command
 *   byte 2  flags: bit 0 MOTOR_FLAG_DRIVING (motors running), bit 1 MOTOR_FLAG_WATCHDOG (the
 *           watchdog has stopped the motors since boot), bit 2 MOTOR_FLAG_HAS_COMMAND
 *   byte 3  accepted commands, mod 256
 *   byte 4  rejected packets (bad length, type, CRC or range), saturating at 255
 *   byte 5  CRC-8 of bytes 0..4
 */
#ifndef SACNAV_MOTOR_PACKET_H
#define SACNAV_MOTOR_PACKET_H

#include <stdint.h>

#define MOTOR_PACKET_TYPE 0xA1
#define MOTOR_PACKET_SIZE 7
#define MOTOR_STATUS_TYPE 0xB1
#define MOTOR_STATUS_SIZE 6
#define MOTOR_PWM_MAX 255       /* counts: the Nano's analogWrite is 8-bit */
#define MOTOR_WATCHDOG_MS 250   /* ms without an accepted command before the motors stop */

/* Results of motor_packet_decode and motor_link_receive. */
#define MOTOR_OK 0
#define MOTOR_ERR_LENGTH 1
#define MOTOR_ERR_TYPE 2
#define MOTOR_ERR_CRC 3
#define MOTOR_ERR_RANGE 4
#define MOTOR_ERR_DUPLICATE 5

#define MOTOR_FLAG_DRIVING 0x01
#define MOTOR_FLAG_WATCHDOG 0x02
#define MOTOR_FLAG_HAS_COMMAND 0x04

/* Linkage of the functions below: static inline for the sketch; the tests define it empty to
 * build a shared library they can call. */
#ifndef MOTOR_PACKET_API
#define MOTOR_PACKET_API static inline
#endif

/* Receiver state: the command in force and the watchdog. */
typedef struct {
    int16_t pwm[2];        /* command in force, counts (motor A, motor B) */
    uint32_t last_ms;      /* time of the last accepted command, ms (millis()) */
    uint8_t last_seq;      /* its sequence number */
    uint8_t has_command;   /* 1 while a command is in force */
    uint8_t watchdog;      /* 1 once the watchdog has stopped the motors */
    uint8_t accepted;      /* accepted commands, mod 256 */
    uint8_t rejected;      /* rejected packets, saturating */
    uint8_t seen;          /* 1 once a command was accepted: last_seq is meaningful */
} motor_link_t;

/* CRC-8/SMBUS over len bytes. */
MOTOR_PACKET_API uint8_t motor_crc8(const uint8_t *data, uint8_t len) {
    uint8_t crc = 0;
    for (uint8_t i = 0; i < len; ++i) {
        crc ^= data[i];
        for (uint8_t bit = 0; bit < 8; ++bit) {
            crc = (crc & 0x80) ? (uint8_t)((crc << 1) ^ 0x07) : (uint8_t)(crc << 1);
        }
    }
    return crc;
}

static inline void motor_put_i16(uint8_t *out, int16_t value) {
    uint16_t u = (uint16_t)value;
    out[0] = (uint8_t)(u & 0xFF);
    out[1] = (uint8_t)(u >> 8);
}

static inline int16_t motor_get_i16(const uint8_t *in) {
    return (int16_t)(uint16_t)((uint16_t)in[0] | ((uint16_t)in[1] << 8));
}

/* Encode a command (no range check: the decoder is the gate). */
MOTOR_PACKET_API void motor_packet_encode(uint8_t seq, int16_t pwm_a, int16_t pwm_b,
                                          uint8_t out[MOTOR_PACKET_SIZE]) {
    out[0] = MOTOR_PACKET_TYPE;
    out[1] = seq;
    motor_put_i16(out + 2, pwm_a);
    motor_put_i16(out + 4, pwm_b);
    out[6] = motor_crc8(out, MOTOR_PACKET_SIZE - 1);
}

/* Check and decode a command; writes seq and pwm only when the result is MOTOR_OK. */
MOTOR_PACKET_API int motor_packet_decode(const uint8_t *buf, uint8_t len, uint8_t *seq, int16_t pwm[2]) {
    if (len != MOTOR_PACKET_SIZE) return MOTOR_ERR_LENGTH;
    if (buf[0] != MOTOR_PACKET_TYPE) return MOTOR_ERR_TYPE;
    if (motor_crc8(buf, MOTOR_PACKET_SIZE - 1) != buf[MOTOR_PACKET_SIZE - 1]) return MOTOR_ERR_CRC;
    int16_t a = motor_get_i16(buf + 2);
    int16_t b = motor_get_i16(buf + 4);
    if (a > MOTOR_PWM_MAX || a < -MOTOR_PWM_MAX || b > MOTOR_PWM_MAX || b < -MOTOR_PWM_MAX) return MOTOR_ERR_RANGE;
    *seq = buf[1];
    pwm[0] = a;
    pwm[1] = b;
    return MOTOR_OK;
}

MOTOR_PACKET_API void motor_link_init(motor_link_t *link) {
    link->pwm[0] = 0;
    link->pwm[1] = 0;
    link->last_ms = 0;
    link->last_seq = 0;
    link->has_command = 0;
    link->watchdog = 0;
    link->accepted = 0;
    link->rejected = 0;
    link->seen = 0;
}

/* Take a received packet at time now_ms. A valid packet with a new sequence number becomes the
 * command in force and feeds the watchdog; anything else leaves the state as it was. */
MOTOR_PACKET_API int motor_link_receive(motor_link_t *link, const uint8_t *buf, uint8_t len, uint32_t now_ms) {
    uint8_t seq;
    int16_t pwm[2];
    int result = motor_packet_decode(buf, len, &seq, pwm);
    if (result != MOTOR_OK) {
        if (link->rejected < 255) link->rejected++;
        return result;
    }
    if (link->seen && seq == link->last_seq) return MOTOR_ERR_DUPLICATE;
    link->pwm[0] = pwm[0];
    link->pwm[1] = pwm[1];
    link->last_seq = seq;
    link->last_ms = now_ms;
    link->has_command = 1;
    link->seen = 1;
    link->accepted++;
    return MOTOR_OK;
}

/* The PWM to apply at time now_ms: the command in force, or zeros once MOTOR_WATCHDOG_MS have
 * passed since it arrived (then the command is dropped, so that nothing can revive it, not even
 * millis() wrapping around after 49.7 days). Returns 1 while driving a command, 0 when stopped. */
MOTOR_PACKET_API uint8_t motor_link_output(motor_link_t *link, uint32_t now_ms, int16_t pwm_out[2]) {
    if (link->has_command && (uint32_t)(now_ms - link->last_ms) >= (uint32_t)MOTOR_WATCHDOG_MS) {
        link->has_command = 0;
        link->pwm[0] = 0;
        link->pwm[1] = 0;
        link->watchdog = 1;
    }
    if (!link->has_command) {
        pwm_out[0] = 0;
        pwm_out[1] = 0;
        return 0;
    }
    pwm_out[0] = link->pwm[0];
    pwm_out[1] = link->pwm[1];
    return 1;
}

MOTOR_PACKET_API void motor_status_encode(const motor_link_t *link, uint8_t out[MOTOR_STATUS_SIZE]) {
    uint8_t flags = 0;
    if (link->has_command && (link->pwm[0] != 0 || link->pwm[1] != 0)) flags |= MOTOR_FLAG_DRIVING;
    if (link->watchdog) flags |= MOTOR_FLAG_WATCHDOG;
    if (link->has_command) flags |= MOTOR_FLAG_HAS_COMMAND;
    out[0] = MOTOR_STATUS_TYPE;
    out[1] = link->last_seq;
    out[2] = flags;
    out[3] = link->accepted;
    out[4] = link->rejected;
    out[5] = motor_crc8(out, MOTOR_STATUS_SIZE - 1);
}

#endif /* SACNAV_MOTOR_PACKET_H */
