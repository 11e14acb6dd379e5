/*
 * simavr_twi_probe.c - the motor sketch on simavr's own TWI slave, driven with simavr's TWI IRQ
 * messages (START|ADDR|WRITE, WRITE, STOP, then START|ADDR, READ|ACK), without motor_bench.c's
 * model. It shows why the bench models the slave itself: with simavr 1.6 a write never yields
 * status 0x60, its first byte arrives twice, and its STOP yields 0xA8 (slave transmitter) instead of
 * 0xA0, so the sketch's receive handler never runs and the motor pins stay as they were; a read
 * sends only the first byte of the status.
 *
 *   gcc -o /tmp/twi_probe hardware/emulator/simavr_twi_probe.c $(pkg-config --cflags --libs simavr)
 *   /tmp/twi_probe build/avr/motor_node-left-<key>/motor_node.hex     (make firmware builds it)
 */
#include <stdio.h>

#include "avr_twi.h"
#include "sim_avr.h"
#include "sim_hex.h"
#include "sim_io.h"

static avr_t *avr;

static double ms(void) { return avr->cycle / 16000.0; }

static void on_status(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq;
    (void)param;
    printf("  %8.3f ms  TWSR 0x%02x\n", ms(), value);
}

static void on_output(struct avr_irq_t *irq, uint32_t value, void *param) {
    (void)irq;
    (void)param;
    avr_twi_msg_irq_t m;
    m.u.v = value;
    printf("  %8.3f ms  slave sends msg 0x%02x addr 0x%02x data 0x%02x\n", ms(), m.u.twi.msg, m.u.twi.addr,
           m.u.twi.data);
}

static void run_ms(double t) {
    uint64_t end = avr->cycle + (uint64_t)(t * 16000);
    while (avr->cycle < end) avr_run(avr);
}

int main(int argc, char **argv) {
    uint32_t size = 0, start = 0;
    uint8_t *image = argc == 2 ? read_ihex_file(argv[1], &size, &start) : NULL;
    if (!image) {
        fprintf(stderr, "usage: %s motor_node.hex\n", argv[0]);
        return 2;
    }
    avr = avr_make_mcu_by_name("atmega328p");
    avr_init(avr);
    avr->frequency = 16000000;
    avr_loadcode(avr, image, size, start);
    avr_irq_t *input = avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_STATUS), on_status, NULL);
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_TWI_GETIRQ(0), TWI_IRQ_OUTPUT), on_output, NULL);
    run_ms(5);

    uint8_t packet[7] = {0xA1, 1, 100, 0, 100, 0, 0};  /* seq 1, PWM (100, 100) */
    for (int i = 0; i < 6; ++i) {  /* CRC-8/SMBUS */
        packet[6] ^= packet[i];
        for (int bit = 0; bit < 8; ++bit)
            packet[6] = (packet[6] & 0x80) ? (uint8_t)((packet[6] << 1) ^ 0x07) : (uint8_t)(packet[6] << 1);
    }
    printf("write to 0x08: START|ADDR|WRITE, 7 x WRITE, STOP\n");
    avr_raise_irq(input, avr_twi_irq_msg(TWI_COND_START | TWI_COND_ADDR | TWI_COND_WRITE, 0x08, packet[0]));
    run_ms(0.2);
    for (int i = 0; i < 7; ++i) {
        avr_raise_irq(input, avr_twi_irq_msg(TWI_COND_WRITE, 0x08, packet[i]));
        run_ms(0.1);
    }
    avr_raise_irq(input, avr_twi_irq_msg(TWI_COND_STOP, 0x08, 0));
    run_ms(5);
    printf("after it: TCCR1A 0x%02x (0x21 if pin 10 were driven by PWM), OCR1B %d, PORTB 0x%02x\n",
           avr->data[0x80], avr->data[0x8A], avr->data[0x25]);

    printf("read from 0x08: START|ADDR, 5 x READ|ACK, STOP\n");
    avr_raise_irq(input, avr_twi_irq_msg(TWI_COND_START | TWI_COND_ADDR, 0x08, 0));
    run_ms(0.2);
    for (int i = 0; i < 5; ++i) {
        avr_raise_irq(input, avr_twi_irq_msg(TWI_COND_READ | TWI_COND_ACK, 0x08, 0));
        run_ms(0.1);
    }
    avr_raise_irq(input, avr_twi_irq_msg(TWI_COND_STOP, 0x08, 0));
    run_ms(1);
    return 0;
}
